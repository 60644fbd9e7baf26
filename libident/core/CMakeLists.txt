# gmaw::core: errors and exit statuses, file output, JSON files with their
# paths, number formatting, and reproducible random numbers.
gmaw_part(core
  PUBLIC_LIBS nlohmann_json::nlohmann_json
  PRIVATE_LIBS OpenSSL::Crypto)
target_compile_definitions(gmaw_core PUBLIC GMAW_VERSION="${PROJECT_VERSION}")
