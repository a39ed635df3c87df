<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header>
    <version>1.0</version>
    <name>broken</name>
  </header>
  <agent>
    <initialConditions>
      <radius>0.5</radius>
  </agent>
</SteerBenchTestCase>
