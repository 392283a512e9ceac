<?xml version="1.0"?>
<!-- A 2-joint test arm for `ig-sim urdf2c`'s surface (tests/unit/test_urdf_collision.c):
     collision_shapes. The numbers are arbitrary test values, no robot's. -->
<robot name="collision_shapes">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="2" effort="10"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision name="l1_body">
      <origin xyz="0.01 0.02 0.15" rpy="0.3 -0.4 1.1"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="2" effort="10"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0.03 0.1"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="l2"/><child link="tool"/>
    <origin xyz="0 0 0.2" rpy="0.5 0 0.2"/>
  </joint>
  <link name="tool">
    <collision>
      <origin xyz="0.02 0 0.05" rpy="0.2 0.7 -0.3"/>
      <geometry><box size="0.1 0.04 0.2"/></geometry>
    </collision>
  </link>
</robot>
