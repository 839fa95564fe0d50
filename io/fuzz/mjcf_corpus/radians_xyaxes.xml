<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <body name="root" pos="0 0 0.9" axisangle="0 0 1 0.5">
      <joint type="free"/>
      <geom type="box" size="0.1 0.1 0.1"/>
      <body name="child" pos="0.2 0 0" xyaxes="0 1 0 -1 0 0">
        <joint type="hinge" axis="0 0 1" range="-1.5 1.5"/>
        <geom type="capsule" size="0.03 0.1" pos="0.1 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
