//! Error messages quote the file's own text in moderation: a huge unknown key is shown by
//! its start and its length, once in the field path and once in the message, not echoed
//! whole twice.

use std::path::Path;
use throng_scene::{parse_str, Format};

#[test]
fn a_ten_megabyte_key_is_not_echoed_in_full() {
    let key = "k".repeat(10 << 20);
    let text = format!("[defaults]\n{key} = 1\n[[agents]]\nposition = [0, 0]\ngoal = [1, 0]\n");
    let e = parse_str(&text, Format::Toml, Path::new("huge.toml")).unwrap_err();
    let m = e.to_string();
    assert!(m.len() < 2000, "{} characters: {}", m.len(), &m[..300]);
    assert!(m.starts_with("huge.toml:2:"), "{m}");
    assert!(m.contains("unknown field"), "{m}");
    assert!(m.contains("(10485760 characters in all)"), "{m}");
    // A short key is quoted whole, with the suggestion.
    let text = "[defaults]\nmax_sped = 1\n[[agents]]\nposition = [0, 0]\ngoal = [1, 0]\n";
    let m = parse_str(text, Format::Toml, Path::new("typo.toml"))
        .unwrap_err()
        .to_string();
    assert!(m.contains("`max_sped`") && m.contains("`max_speed`"), "{m}");
    assert!(!m.contains("characters in all"), "{m}");
}

#[test]
fn a_truncated_xml_file_is_reported_where_it_ends() {
    let whole = r#"<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header> <version>1.0</version> <name>cut</name> </header>
  <agent> <name>a</name>
    <initialConditions> <radius>0.5</radius>
"#;
    let e = parse_str(whole, Format::SteerSuiteXml, Path::new("cut.xml")).unwrap_err();
    let m = e.to_string();
    // Four lines and the empty fifth after the last newline: the error is there.
    assert_eq!((e.line, e.column), (Some(5), Some(1)), "{m}");
    assert!(m.contains("cut short"), "{m}");
    let cut = &whole[..whole.len() - 10];
    let e = parse_str(cut, Format::SteerSuiteXml, Path::new("cut.xml")).unwrap_err();
    let last_line = cut.lines().last().unwrap();
    assert_eq!(e.line, Some(4), "{e}");
    assert_eq!(e.column, Some(last_line.chars().count() + 1), "{e}");
}

#[test]
fn no_rust_type_names_in_messages() {
    for (text, format, name) in [
        ("simulation = [1]\n", Format::Toml, "a.toml"),
        (
            r#"{"simulation": [1], "agents": []}"#,
            Format::Json,
            "a.json",
        ),
    ] {
        let m = parse_str(text, format, Path::new(name))
            .unwrap_err()
            .to_string();
        assert!(!m.contains("Raw") && !m.contains("struct"), "{m}");
        assert!(
            m.contains("simulation: invalid length 1, expected a table"),
            "{m}"
        );
    }
}
