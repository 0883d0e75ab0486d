# Tutorial: the same information from the command line.
coolkit rates list
coolkit rates show hg97 --case B --T 1e4,1e6 --format csv | head -n 8
