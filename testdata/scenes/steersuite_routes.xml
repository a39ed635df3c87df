<!-- A small test case in SteerSuite's format for the runner's tests: an agent inside a
     U of three boxes whose open side faces away from its target, so that only a planned
     route gets it out; an emitter whose agents walk into a box-shaped goal region; and an
     agent that stands idle. -->
<?xml version="1.0" ?>
<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header>
    <version>1.0</version>
    <name>routes</name>
    <worldBounds>
      <xmin>-20</xmin> <xmax>20</xmax> <ymin>0</ymin> <ymax>0</ymax> <zmin>-20</zmin> <zmax>20</zmax>
    </worldBounds>
  </header>

  <!-- The U: closed towards +x, open towards -x. -->
  <obstacle> <xmin>2</xmin> <xmax>3</xmax> <ymin>0</ymin> <ymax>1</ymax> <zmin>-4</zmin> <zmax>4</zmax> </obstacle>
  <obstacle> <xmin>-4</xmin> <xmax>2</xmax> <ymin>0</ymin> <ymax>1</ymax> <zmin>3</zmin> <zmax>4</zmax> </obstacle>
  <obstacle> <xmin>-4</xmin> <xmax>2</xmax> <ymin>0</ymin> <ymax>1</ymax> <zmin>-4</zmin> <zmax>-3</zmax> </obstacle>

  <agent>
    <name>trapped</name>
    <initialConditions>
      <radius>0.5</radius>
      <position> <x>0</x> <y>0</y> <z>0</z> </position>
      <direction> <x>1</x> <y>0</y> <z>0</z> </direction>
      <speed>0</speed>
    </initialConditions>
    <goalSequence>
      <seekStaticTarget>
        <targetLocation> <x>10</x> <y>0</y> <z>0</z> </targetLocation>
        <desiredSpeed>1.3</desiredSpeed>
        <timeDuration>1000.0</timeDuration>
      </seekStaticTarget>
    </goalSequence>
  </agent>

  <agentEmitter>
    <initialConditions>
      <radius>0.4</radius>
      <position> <x>-10</x> <y>0</y> <z>12</z> </position>
      <direction> <x>1</x> <y>0</y> <z>0</z> </direction>
      <speed>0</speed>
    </initialConditions>
    <goalSequence>
      <seekAxisAlignedBoxRegion>
        <targetLocation> <x>12</x> <y>0</y> <z>12</z> </targetLocation>
        <desiredSpeed>1.5</desiredSpeed>
        <timeDuration>1000.0</timeDuration>
        <goalRegionBounds>
          <xmin>10</xmin> <xmax>14</xmax> <ymin>0</ymin> <ymax>0</ymax> <zmin>10</zmin> <zmax>14</zmax>
        </goalRegionBounds>
      </seekAxisAlignedBoxRegion>
    </goalSequence>
  </agentEmitter>

  <agent>
    <name>bystander</name>
    <initialConditions>
      <radius>0.5</radius>
      <position> <x>-10</x> <y>0</y> <z>-12</z> </position>
      <direction> <x>1</x> <y>0</y> <z>0</z> </direction>
      <speed>0</speed>
    </initialConditions>
    <goalSequence>
      <idle> <timeDuration>10</timeDuration> </idle>
    </goalSequence>
  </agent>
</SteerBenchTestCase>
