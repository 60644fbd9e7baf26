# gmaw::design: root-locus design of the switched PID, its discrete-time
# verification, and the switched closed-loop simulation that runs the
# firmware's controller core on the host. It uses the model, the logs, the
# simulator and the report machinery, never the identification.
gmaw_part(design DEPENDS core model log sim report controller PRIVATE_LIBS NLopt::nlopt_cxx
          Threads::Threads)
