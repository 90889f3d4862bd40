<?xml version="1.0"?>
<!-- The paper's three-finger, one-actuator hand (Section 5, Fig. 3) as URDF, in metres and
     radians: the same hand as paper_hand.toml (its comments give the geometry). The palm
     link's frame is the hand frame F_H (+z the axle and the approach direction); finger i
     is hinged at radius 10 mm, turned by 2π(i−1)/3 about z, and rotates about its y axis;
     its link carries the 5 mm ball fingertip 60 mm along z. The numbers are those of
     paper_hand.toml converted exactly (120° = 2.0943951023931953 rad, 10 mm = 0.01 m), so
     that both files give the same hand to the last bit. The manifest beside this file
     (paper_hand.grasplan.toml) names the palm, the fingers and the fingertip direction. -->
<robot name="paper_three_finger_hand">
  <link name="palm"/>
  <link name="finger_1"><collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.005"/></geometry></collision></link>
  <link name="finger_2"><collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.005"/></geometry></collision></link>
  <link name="finger_3"><collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.005"/></geometry></collision></link>
  <joint name="hinge_1" type="revolute">
    <parent link="palm"/><child link="finger_1"/>
    <origin xyz="0.01 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5707963267948966" effort="1" velocity="1"/>
  </joint>
  <joint name="hinge_2" type="revolute">
    <parent link="palm"/><child link="finger_2"/>
    <origin xyz="-0.005 0.008660254037844385 0" rpy="0 0 2.0943951023931953"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5707963267948966" effort="1" velocity="1"/>
  </joint>
  <joint name="hinge_3" type="revolute">
    <parent link="palm"/><child link="finger_3"/>
    <origin xyz="-0.005 -0.008660254037844385 0" rpy="0 0 4.1887902047863905"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5707963267948966" effort="1" velocity="1"/>
  </joint>
</robot>
