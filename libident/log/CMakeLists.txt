# gmaw::log: weld logs (read, write), their segmentation into phases, and
# the paper's weld measures (tables 7 and 9).
gmaw_part(log DEPENDS core model PRIVATE_LIBS FastFloat::fast_float)
