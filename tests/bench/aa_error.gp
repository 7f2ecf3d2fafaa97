# aa_error.gp - the anti-aliasing bench's plot (tests/bench/aa.sh writes
# the data): RMSE against the 16 x 16 reference, in 8-bit sRGB codes,
# over primary rays a pixel (left) and over render seconds (right), for
# vecino --aa 1/2/4/8 and POV-Ray -A, +AM1 and +AM2, every object.
#   gnuplot -e "datafile='tests/bench/aa.dat'; outfile='tests/bench/aa_error.png'" tests/bench/aa_error.gp
if (!exists("datafile")) datafile = 'tests/bench/aa.dat'
if (!exists("outfile")) outfile = 'tests/bench/aa_error.png'
set terminal pngcairo size 1200,520 noenhanced
set output outfile
set multiplot layout 1,2 title 'anti-aliasing: error against the 16 x 16 reference'
set logscale x
set grid
set key top right
set ylabel 'RMSE, 8-bit sRGB'
set xlabel 'primary rays a pixel'
plot datafile using (strcol(2) eq 'vecino1' || strcol(2) eq 'vecino2' || strcol(2) eq 'vecino4' || strcol(2) eq 'vecino8' ? $3 : 1/0):5 with points pt 7 ps 1.2 title 'vecino --aa 1/2/4/8', \
     datafile using (strcol(2) eq 'povraynone' || strcol(2) eq 'povray1' || strcol(2) eq 'povray2' ? $3 : 1/0):5 with points pt 5 ps 1.2 title 'POV-Ray -A, +AM1, +AM2'
set xlabel 'render seconds'
plot datafile using (strcol(2) eq 'vecino1' || strcol(2) eq 'vecino2' || strcol(2) eq 'vecino4' || strcol(2) eq 'vecino8' ? $4 : 1/0):5 with points pt 7 ps 1.2 title 'vecino --aa 1/2/4/8', \
     datafile using (strcol(2) eq 'povraynone' || strcol(2) eq 'povray1' || strcol(2) eq 'povray2' ? $4 : 1/0):5 with points pt 5 ps 1.2 title 'POV-Ray -A, +AM1, +AM2'
unset multiplot
