"""`python -P -m grl.kernel -f CONNECTION_FILE`: what a kernelspec's argv runs."""

from grl.kernel.kernel import main

main()
