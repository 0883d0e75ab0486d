# Tutorial: the same information from the command line.
coolkit rates list
coolkit rates show hg97 --case B --T 1e4,1e6 --format csv -o hg97_B.csv
head -n 8 hg97_B.csv
