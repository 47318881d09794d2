# __float128 needs GCC's libquadmath; without it (another compiler, a core-only
# machine) the reference, the stability suite and the benchmark are left out.
quadmath_dep = cc.find_library('quadmath', required : false)
have_model_quad = quadmath_dep.found() and cc.has_header('quadmath.h')
if have_model_quad
  # __float128 and its Q constants are GNU C: this one target is gnu99, not pedantic.
  # It takes one factor from the library's internals: the cubic ellipse's TRT power
  # scale, a table of the traced ellipse (model_quad.h).
  model_quad = static_library('model_quad', 'model_quad.c', 'ellipse_quad.c',
    override_options : ['c_std=gnu99', 'warning_level=2'],
    dependencies : [quadmath_dep, m_dep, marschner_internal_dep])
  model_quad_dep = declare_dependency(link_with : model_quad,
    include_directories : include_directories('.'),
    dependencies : [quadmath_dep, m_dep, marschner_internal_dep])
endif
