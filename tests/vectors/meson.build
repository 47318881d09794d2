# Vectors shared by the C tests and the Rust consumer, computed from closed forms
# by make_vectors.py (never by the library).
vector_files = files('bcsdf.csv', 'validation.csv')

check_vectors_exe = executable('check-vectors', 'check_vectors.c',
  dependencies : [marschner_dep, m_dep], link_whole : isa_guard)
test('vectors-c', check_vectors_exe, args : vector_files, suite : ['vectors', 'isa'],
  priority : test_priority['vectors-c'])
foreach isa : isa_names
  test('vectors-c@' + isa, check_vectors_exe, args : vector_files, env : {'MARSCHNER_ISA' : isa},
    suite : ['isa', 'isa-' + isa, 'isa-rerun'], priority : test_priority['vectors-c'])
endforeach

# The committed files are what make_vectors.py writes.
test('vectors-reproducible', python3,
  args : [files('make_vectors.py'), '--check', meson.current_source_dir()],
  suite : 'scripts')

# The normal tail's coefficients committed in libmarschner/src are what their script
# writes.
test('normal-coefficients-reproducible', python3,
  args : [files('../../scripts/normal-coefficients.py'), '--check',
          files('../../libmarschner/src/normal_coefficients.h')],
  suite : 'scripts')
# The i0e coefficients committed in libmarschner/src are what their script writes.
test('i0e-coefficients-reproducible', python3,
  args : [files('../../scripts/i0e-coefficients.py'), '--check',
          files('../../libmarschner/src/i0e_coefficients.h')],
  suite : 'scripts')
