# Command-line tools. Each lives in a folder of its own.
subdir('marschner-eval')
if have_model_quad
  subdir('marschner-bench')
endif
subdir('marschner-plan')

# The ray tracer, the report and the table module they share are C++17.
if add_languages('cpp', required : get_option('tools'), native : false)
  subdir('tables')
  subdir('marschner-trace')
  subdir('marschner-compare')
  subdir('marschner-fit')
  subdir('marschner-bake')
endif
