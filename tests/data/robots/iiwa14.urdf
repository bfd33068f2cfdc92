<?xml version="1.0"?>
<!-- KUKA LBR iiwa 14 R820, written for tframe's tests from its published standard DH table:
     a = 0, d = (0.36, 0, 0.42, 0, 0.4, 0, 0.126),
     alpha = (-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0). Joint i's origin is
     Rx(alpha_{i-1}) Tz(d_i) (a = 0), its axis z; link i is DH frame i before its Rx(alpha_i);
     tool0 is DH frame 7. The joints are listed from the tool down (children first). -->
<robot name="iiwa14">
  <joint name="iiwa_tool0" type="fixed">
    <parent link="iiwa_link_7"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/><child link="iiwa_link_7"/>
    <origin xyz="0 -0.126 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="40" velocity="2.3"/>
  </joint>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/><child link="iiwa_link_6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="40" velocity="2.3"/>
  </joint>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/><child link="iiwa_link_5"/>
    <origin xyz="0 0.4 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="110" velocity="2.27"/>
  </joint>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/><child link="iiwa_link_4"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="176" velocity="2.27"/>
  </joint>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/><child link="iiwa_link_3"/>
    <origin xyz="0 -0.42 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="176" velocity="1.75"/>
  </joint>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/><child link="iiwa_link_2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="320" velocity="1.48"/>
  </joint>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/><child link="iiwa_link_1"/>
    <origin xyz="0 0 0.36" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="320" velocity="1.48"/>
  </joint>
  <link name="tool0"/>
  <link name="iiwa_link_7"/>
  <link name="iiwa_link_6"/>
  <link name="iiwa_link_5"/>
  <link name="iiwa_link_4"/>
  <link name="iiwa_link_3"/>
  <link name="iiwa_link_2"/>
  <link name="iiwa_link_1"/>
  <link name="iiwa_link_0"/>
</robot>
