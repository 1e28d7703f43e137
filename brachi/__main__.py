"""``python -m brachi``: the same as the ``brachi`` command."""

from brachi.cli import main

if __name__ == "__main__":
    main()
