"""The task for others: `brachi.load` (dm_control) and the Gymnasium environment."""
