<!-- The paper's three-finger, one-actuator hand (Section 5, Fig. 3) as MJCF, in metres and
     radians: the same hand as paper_hand.toml and paper_hand.urdf. The palm body's frame
     is the hand frame F_H (+z the axle and the approach direction); finger i is hinged at
     radius 10 mm, turned by 2π(i−1)/3 about z (an Euler angle about z), and rotates about
     its y axis; its body carries the 5 mm ball fingertip 60 mm along z. One actuator closes
     the three (the manifest's shared coupling). The manifest beside this file
     (paper_hand_mjcf.grasplan.toml) names the palm, the fingers and the fingertip
     direction. -->
<mujoco model="paper_three_finger_hand">
  <compiler angle="radian"/>
  <default>
    <joint type="hinge" axis="0 1 0" range="0 1.5707963267948966"/>
    <default class="tip">
      <geom type="sphere" size="0.005" pos="0 0 0.06"/>
    </default>
  </default>
  <worldbody>
    <body name="palm">
      <body name="finger_1" pos="0.01 0 0" childclass="tip">
        <joint name="hinge_1"/>
        <geom/>
      </body>
      <body name="finger_2" pos="-0.005 0.008660254037844385 0" euler="0 0 2.0943951023931953" childclass="tip">
        <joint name="hinge_2"/>
        <geom/>
      </body>
      <body name="finger_3" pos="-0.005 -0.008660254037844385 0" euler="0 0 4.1887902047863905" childclass="tip">
        <joint name="hinge_3"/>
        <geom/>
      </body>
    </body>
  </worldbody>
</mujoco>
