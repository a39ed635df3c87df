<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header>
    <version>1.0</version>
    <name>box goal without bounds</name>
    <worldBounds>
      <xmin>-10</xmin> <xmax>10</xmax> <ymin>0</ymin> <ymax>0</ymax> <zmin>-10</zmin> <zmax>10</zmax>
    </worldBounds>
  </header>
  <agent>
    <initialConditions>
      <radius>0.5</radius>
      <position> <x>0</x> <y>0</y> <z>0</z> </position>
    </initialConditions>
    <goalSequence>
      <seekAxisAlignedBoxRegion>
        <targetLocation> <x>5</x> <y>0</y> <z>0</z> </targetLocation>
        <desiredSpeed>1.3</desiredSpeed>
      </seekAxisAlignedBoxRegion>
    </goalSequence>
  </agent>
</SteerBenchTestCase>
