"""The shipped scenarios, installed as package data (`brachi.assets.scenarios`): read them
with `brachi.assets.shipped_scenario`, copy them to edit with `brachi examples DIR`."""
