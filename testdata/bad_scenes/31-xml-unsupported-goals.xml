<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header>
    <version>1.0</version>
    <name>only dynamic goals</name>
    <worldBounds>
      <xmin>-10</xmin> <xmax>10</xmax> <ymin>0</ymin> <ymax>0</ymax> <zmin>-10</zmin> <zmax>10</zmax>
    </worldBounds>
  </header>
  <agent>
    <name>A</name>
    <initialConditions>
      <radius>0.5</radius>
      <position> <x>0</x> <y>0</y> <z>0</z> </position>
      <direction> <x>1</x> <y>0</y> <z>0</z> </direction>
      <speed>0</speed>
    </initialConditions>
    <goalSequence>
      <fleeDynamicTarget>
        <targetName>A</targetName>
        <random>false</random>
        <desiredSpeed>1.3</desiredSpeed>
        <timeDuration>1000.0</timeDuration>
      </fleeDynamicTarget>
    </goalSequence>
  </agent>
</SteerBenchTestCase>
