# The parts that read, model, simulate and identify the weld, and the report
# machinery every tool draws its pages with. Dependencies point one way:
#
#   core <- model <- log <- sim
#   core <- report
#   core, model, log, report <- ident
add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(log)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(ident)
