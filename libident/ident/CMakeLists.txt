# gmaw::ident: prediction-error identification of the circuit's parameters
# from weld logs (output-error predictor, each phase over all of its
# segments at once), its statistics, model.json and its report.
gmaw_part(ident DEPENDS core model log report
  PRIVATE_LIBS Ceres::ceres NLopt::nlopt_cxx OpenSSL::Crypto)
