from tgc.cli import run

run()
