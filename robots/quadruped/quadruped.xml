<mujoco model="quadruped">
  <!-- A small research quadruped of our own design for tres (docs/bring-your-own-robot.md):
       a 0.30 x 0.16 x 0.05 m body, four legs of three joints (hip roll, hip pitch, knee) with
       their hips 3 cm outside the body's sides (a wide stance), 10 cm thigh and shin, 1.6 kg
       in all. At rest (every angle 0) the knees point forward and each foot is under its hip.
       Motors take torque: tres closes the servo's velocity loop around them every step
       (quadruped.json, "servo"). -->
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.005" integrator="Euler" cone="pyramidal"/>
  <size nstack="100000"/>
  <default>
    <geom contype="1" conaffinity="0" condim="3" friction="0.9 0.005 0.0001" rgba="0.75 0.6 0.3 1"/>
    <joint type="hinge" limited="true" range="-1.57 1.57" armature="0.003" damping="0.01"/>
    <motor ctrllimited="false"/>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="5 5 0.1" contype="0" conaffinity="1" rgba="0.85 0.85 0.85 1"/>
    <body name="torso" pos="0 0 0.2">
      <freejoint name="root"/>
      <geom name="torso" type="box" size="0.15 0.08 0.025" mass="0.9" rgba="0.3 0.3 0.35 1"/>
      <body name="fr_hip" pos="0.13 -0.11 0">
        <joint name="fr_hip_roll" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="fr_hip" type="sphere" size="0.018" mass="0.04"/>
        <body name="fr_thigh">
          <joint name="fr_hip_pitch" axis="0 1 0"/>
          <geom name="fr_thigh" type="capsule" size="0.012" fromto="0 0 0 0.05 0 -0.0866" mass="0.08"/>
          <body name="fr_shin" pos="0.05 0 -0.0866">
            <joint name="fr_knee" axis="0 1 0"/>
            <geom name="fr_foot" type="capsule" size="0.01" fromto="0 0 0 -0.05 0 -0.0866" mass="0.05"/>
          </body>
        </body>
      </body>
      <body name="fl_hip" pos="0.13 0.11 0">
        <joint name="fl_hip_roll" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="fl_hip" type="sphere" size="0.018" mass="0.04"/>
        <body name="fl_thigh">
          <joint name="fl_hip_pitch" axis="0 1 0"/>
          <geom name="fl_thigh" type="capsule" size="0.012" fromto="0 0 0 0.05 0 -0.0866" mass="0.08"/>
          <body name="fl_shin" pos="0.05 0 -0.0866">
            <joint name="fl_knee" axis="0 1 0"/>
            <geom name="fl_foot" type="capsule" size="0.01" fromto="0 0 0 -0.05 0 -0.0866" mass="0.05"/>
          </body>
        </body>
      </body>
      <body name="rr_hip" pos="-0.13 -0.11 0">
        <joint name="rr_hip_roll" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="rr_hip" type="sphere" size="0.018" mass="0.04"/>
        <body name="rr_thigh">
          <joint name="rr_hip_pitch" axis="0 1 0"/>
          <geom name="rr_thigh" type="capsule" size="0.012" fromto="0 0 0 0.05 0 -0.0866" mass="0.08"/>
          <body name="rr_shin" pos="0.05 0 -0.0866">
            <joint name="rr_knee" axis="0 1 0"/>
            <geom name="rr_foot" type="capsule" size="0.01" fromto="0 0 0 -0.05 0 -0.0866" mass="0.05"/>
          </body>
        </body>
      </body>
      <body name="rl_hip" pos="-0.13 0.11 0">
        <joint name="rl_hip_roll" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="rl_hip" type="sphere" size="0.018" mass="0.04"/>
        <body name="rl_thigh">
          <joint name="rl_hip_pitch" axis="0 1 0"/>
          <geom name="rl_thigh" type="capsule" size="0.012" fromto="0 0 0 0.05 0 -0.0866" mass="0.08"/>
          <body name="rl_shin" pos="0.05 0 -0.0866">
            <joint name="rl_knee" axis="0 1 0"/>
            <geom name="rl_foot" type="capsule" size="0.01" fromto="0 0 0 -0.05 0 -0.0866" mass="0.05"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="fr_hip_roll" joint="fr_hip_roll"/>
    <motor name="fr_hip_pitch" joint="fr_hip_pitch"/>
    <motor name="fr_knee" joint="fr_knee"/>
    <motor name="fl_hip_roll" joint="fl_hip_roll"/>
    <motor name="fl_hip_pitch" joint="fl_hip_pitch"/>
    <motor name="fl_knee" joint="fl_knee"/>
    <motor name="rr_hip_roll" joint="rr_hip_roll"/>
    <motor name="rr_hip_pitch" joint="rr_hip_pitch"/>
    <motor name="rr_knee" joint="rr_knee"/>
    <motor name="rl_hip_roll" joint="rl_hip_roll"/>
    <motor name="rl_hip_pitch" joint="rl_hip_pitch"/>
    <motor name="rl_knee" joint="rl_knee"/>
  </actuator>
</mujoco>
