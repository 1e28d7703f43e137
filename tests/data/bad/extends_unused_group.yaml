# expect: 4:3: joint_groups.suporting arm: joint group 'suporting arm' is not in ../../../behaviours/overhand.yaml and no behaviour uses it (did you mean 'supporting arm'?)
extends: ../../../behaviours/overhand.yaml
joint_groups:
  suporting arm: {shoulder_pitch: [shoulder_pitch_r], elbow: [elbow_r]}
