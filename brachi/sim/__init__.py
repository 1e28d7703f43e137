"""The simulated rig on MuJoCo through dm_control: robot, ladder, grippers, the step loop."""
