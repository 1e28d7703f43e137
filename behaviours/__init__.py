"""The shipped behaviour trees, installed as package data (`brachi.assets.behaviours`): copy
them to edit with `brachi examples DIR`."""
