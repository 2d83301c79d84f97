<?xml version="1.0"?>
<!-- A made-up six-joint arm for armflow-urdf's tests (see README.md). MIT OR Apache-2.0. -->
<robot name="twist6">
  <link name="world"/>
  <link name="base">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.1 -0.05 0.02" rpy="0 0 0.3"/>
  </joint>
  <link name="turret">
    <collision>
      <origin xyz="0 0 0.08" rpy="0.1 0 0"/>
      <geometry><box size="0.12 0.1 0.16"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="turret"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="1" velocity="1"/>
  </joint>
  <link name="upper">
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="turret"/>
    <child link="upper"/>
    <origin xyz="0.02 0 0.16" rpy="1.5707963267948966 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.8" upper="1.8" effort="1" velocity="1"/>
  </joint>
  <link name="elbow_plate">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <joint name="upper_to_plate" type="fixed">
    <parent link="upper"/>
    <child link="elbow_plate"/>
    <origin xyz="0 0.01 0.4" rpy="0 0.2 0"/>
  </joint>
  <link name="fore">
    <collision>
      <origin xyz="-0.05 -0.03 0.02" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/wedge.stl" scale="1 1 1.5"/></geometry>
    </collision>
  </link>
  <joint name="j3" type="revolute">
    <parent link="elbow_plate"/>
    <child link="fore"/>
    <origin xyz="0 0 0.03" rpy="-0.4 0.3 1.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.2" effort="1" velocity="1"/>
  </joint>
  <link name="wrist1">
    <collision>
      <geometry><box size="0.06 0.06 0.08"/></geometry>
    </collision>
  </link>
  <joint name="j4" type="continuous">
    <parent link="fore"/>
    <child link="wrist1"/>
    <origin xyz="0 0 0.32" rpy="0 0 0.7"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wrist2">
    <collision>
      <origin xyz="0 0 0.03" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="j5" type="revolute">
    <parent link="wrist1"/>
    <child link="wrist2"/>
    <origin xyz="0 0 0.06" rpy="0 -1.5707963267948966 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-2.0" upper="2.0" effort="1" velocity="1"/>
  </joint>
  <link name="flange">
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="j6" type="revolute">
    <parent link="wrist2"/>
    <child link="flange"/>
    <origin xyz="0.05 0 0.05" rpy="0.5 -0.25 2.0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-6.0" upper="6.0" effort="1" velocity="1"/>
  </joint>
  <link name="tool_mount"/>
  <joint name="flange_to_mount" type="fixed">
    <parent link="flange"/>
    <child link="tool_mount"/>
    <origin xyz="0 0 0.02" rpy="0 0 0.785"/>
  </joint>
  <link name="tcp"/>
  <joint name="mount_to_tcp" type="fixed">
    <parent link="tool_mount"/>
    <child link="tcp"/>
    <origin xyz="0.01 0 0.08" rpy="3.14159 0 0"/>
  </joint>
</robot>
