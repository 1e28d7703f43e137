# fine as a behaviour file, but no trial can run it: nothing releases the free hand
extends: ../../../../behaviours/overhand.yaml
coordinators:
  locomotion:
    release: none
