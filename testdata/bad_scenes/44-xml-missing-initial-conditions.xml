<!-- A comment before the declaration, as SteerSuite's own files have. -->
<?xml version="1.0"?>
<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header>
    <version>1.0</version>
    <name>no initial conditions</name>
    <worldBounds>
      <xmin>-10</xmin> <xmax>10</xmax> <ymin>0</ymin> <ymax>0</ymax> <zmin>-10</zmin> <zmax>10</zmax>
    </worldBounds>
  </header>
  <agent>
    <goalSequence>
      <seekStaticTarget>
        <targetLocation> <x>5</x> <y>0</y> <z>0</z> </targetLocation>
        <desiredSpeed>1.3</desiredSpeed>
        <timeDuration>1000.0</timeDuration>
      </seekStaticTarget>
    </goalSequence>
  </agent>
</SteerBenchTestCase>
