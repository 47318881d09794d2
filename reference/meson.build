quadmath_dep = cc.find_library('quadmath')
# __float128 and its Q constants are GNU C: this one target is gnu99, not pedantic.
model_quad = static_library('model_quad', 'model_quad.c',
  include_directories : include_directories('../libmarschner/include'),
  override_options : ['c_std=gnu99', 'warning_level=2'],
  dependencies : [quadmath_dep, m_dep])
model_quad_dep = declare_dependency(link_with : model_quad,
  include_directories : include_directories('.'),
  dependencies : [quadmath_dep, m_dep])
