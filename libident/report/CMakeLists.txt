# gmaw::report: the HTML report pages and their gnuplot figures.
gmaw_part(report DEPENDS core)
