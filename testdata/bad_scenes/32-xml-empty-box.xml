<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header>
    <version>1.0</version>
    <name>flat box</name>
    <worldBounds>
      <xmin>-10</xmin> <xmax>10</xmax> <ymin>0</ymin> <ymax>0</ymax> <zmin>-10</zmin> <zmax>10</zmax>
    </worldBounds>
  </header>
  <obstacle>
    <xmin>2</xmin> <xmax>2</xmax> <ymin>0</ymin> <ymax>1</ymax> <zmin>-1</zmin> <zmax>1</zmax>
  </obstacle>
  <agent>
    <initialConditions>
      <radius>0.5</radius>
      <position> <x>0</x> <y>0</y> <z>0</z> </position>
      <direction> <x>1</x> <y>0</y> <z>0</z> </direction>
      <speed>0</speed>
    </initialConditions>
    <goalSequence>
      <seekStaticTarget>
        <targetLocation> <x>5</x> <y>0</y> <z>0</z> </targetLocation>
        <desiredSpeed>1.3</desiredSpeed>
        <timeDuration>1000.0</timeDuration>
      </seekStaticTarget>
    </goalSequence>
  </agent>
</SteerBenchTestCase>
