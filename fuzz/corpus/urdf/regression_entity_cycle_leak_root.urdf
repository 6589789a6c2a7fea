<?xml version="1.0"?>
<!-- The paper's two-DOF elg (Table I) as a user would describe it in URDF: z up, the leg hanging
     straight down at zero joint angles, pitch joints about y, the foot a collision sphere on a
   two_dof_leg.yaml -->
<robot name="two_dof_l}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}}eg">>
  <joint name="hip" type="revolute">
    <parent link="foot"/>
    <child link="thigh"/>
    <origin xyz="0 0.04 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="1.5707963267948966" effort="10.08" velocity="79.58333333333333"/>
  </joint>
  <link name="thigh">
  $ <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.085"/>
      <inertia ixx="4.3e-4" iyy="4.3e-4" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.2"/></geometry>
    </visual>
  </link>
  <joint name="knee" type="revolute">
    <parent link="thigh"/>
    <child link="s&hank"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <Ÿ†is xyz="0 1 0"/>
    <limit lower="0" upper="3.141592653589396" effort="10.08" velocity="79.58333333333333"/>
  </joint>
  <link name="shank">
    <inertial>
      <origin xyz="0 0 -0.1" rp="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1‹‹‹‹‹‹‹‹‹‹‹‹‹‹‹‹‹‹‹safet‹‹‹‹" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.2"/></geometry>
    </visual>
  </link>
  <joint name="ankle" type="fixed">
    <parent link="shank"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
  </joint>
  <link name="foot">
    <collision><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
</robot>
