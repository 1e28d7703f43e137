# expect: 4:3: joint_groups.supporting yaw: joint 'shoulder_yaw_l' would be driven by both body rotation 2.yaw and arm reaching.shoulder_yaw in coordinator 'locomotion' (the behaviour inherited from {root}/behaviours/overhand.yaml:114)
extends: ../../../behaviours/overhand.yaml
joint_groups:
  supporting yaw:   # now the free arm's yaw, which the inherited arm reaching drives too
    yaw: [shoulder_yaw_l]
