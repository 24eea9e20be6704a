from grl.cli import run

run()
