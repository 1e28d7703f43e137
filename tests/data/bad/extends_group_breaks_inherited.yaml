# expect: 4:3: joint_groups.legs: channels ['hip_pitch', 'knee'] do not match group 'legs' channels ['hip'] (the behaviour inherited from {root}/behaviours/overhand.yaml:44)
extends: ../../../behaviours/overhand.yaml
joint_groups:
  legs:
    hip: [hip_pitch_l, hip_pitch_r]
