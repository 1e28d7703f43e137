"""What the commands draw, kept apart from the commands: the behaviour tree (`tree`), two
trees side by side (`diff`), and a trial played back in MuJoCo's viewer (`player`)."""
