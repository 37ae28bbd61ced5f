"""Command implementations behind ``lerobot-play <command>``; each module has ``main(argv)``."""
