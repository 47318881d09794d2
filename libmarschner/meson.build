# The C99 core: libm only.
core_inc = include_directories('include')

core_sources = files(
  'src/azimuthal.c',
  'src/azimuthal_ellipse.c',
  'src/cubic.c',
  'src/eval.c',
  'src/eval_dirs.c',
  'src/gradient.c',
  'src/exit_angle.c',
  'src/exit_cubic.c',
  'src/exit_exact.c',
  'src/exit_ellipse.c',
  'src/frame.c',
  'src/longitudinal.c',
  'src/model.c',
  'src/normal.c',
  'src/params.c',
  'src/plan.c',
  'src/power.c',
  'src/proposal.c',
  'src/result.c',
  'src/sample.c',
  'src/table.c',
  'src/version.c',
  'src/simd/dispatch.c',
)

version_script = meson.current_source_dir() / 'src/libmarschner.map'

# The vector kernels (src/simd/kernels.c), compiled once per x86-64 instruction set
# and all linked in; dispatch.c picks one at model creation. Elsewhere, or with
# -Dsimd=disabled, only the scalar path is built. -fno-math-errno lets sqrt
# vectorise (the kernels call no other libm function); -fno-trapping-math lets gcc
# if-convert a select on a comparison of doubles (an ordered compare may raise
# FE_INVALID; without it every ternary is a branch and no lane loop vectorises);
# neither changes a value. Never -ffast-math, which would reorder the
# cancellation-free formulas and break NaN and inf.
simd_objects = []
simd_kernels_built = false # tests/meson.build builds per-ISA tests where true
# The scalar path unfused too (gcc's c99 default; clang fuses within a statement
# where the target has FMA): the kernels that give its bits (docs/simd.md) must
# round as it does, whatever -march a build adds.
core_args = ['-DMARSCHNER_BUILDING_LIBRARY'] + cc.get_supported_arguments('-ffp-contract=off')
simd_isas = [
  ['sse2', ['-msse2']],
  ['avx2', ['-mavx2', '-mfma']],
  ['avx512', ['-mavx512f', '-mavx512dq', '-mavx512vl', '-mfma', '-mprefer-vector-width=512']],
]
# -ffp-contract=off (c99's default in gcc, written out): a * b + c fused on the FMA
# ISAs measured up to 5e-12 from the scalar path on values near 1e-143 (the
# exponents of M_p and A round differently), 2e-13 unfused, as on SSE2.
simd_common = ['-fopenmp-simd', '-fno-math-errno', '-fno-trapping-math', '-ffp-contract=off']
# clang cannot vectorise an `omp simd` loop that UBSan instruments (each check
# branches to its handler) and warns "loop not vectorized" for every one: such a
# build (the fuzzers') checks the kernels' values, not their speed.
if cc.get_id() == 'clang' and get_option('b_sanitize').contains('undefined')
  simd_common += ['-Wno-pass-failed']
endif
if get_option('simd') == 'auto' and host_machine.cpu_family() == 'x86_64' and \
   cc.get_argument_syntax() == 'gcc' and cc.has_multi_arguments(simd_common + simd_isas[2][1])
  foreach isa : simd_isas
    kernel_lib = static_library('marschner_simd_' + isa[0],
      'src/simd/kernels.c', 'src/simd/exact_kernel.c', 'src/simd/frame_kernels.c',
      'src/simd/table_kernel.c', 'src/simd/pdf_kernel.c',
      include_directories : [core_inc, include_directories('src')],
      dependencies : m_dep,
      gnu_symbol_visibility : 'hidden',
      c_args : core_args + simd_common + isa[1] + ['-DSIMD_ISA=' + isa[0]],
      pic : true,
      install : false)
    simd_objects += kernel_lib.extract_all_objects(recursive : false)
  endforeach
  core_args += ['-DMARSCHNER_SIMD']
  simd_kernels_built = true
endif

# Objects built once, hidden by default; the shared library takes them whole and
# the tests of internal pieces link them directly.
core_static = static_library('marschner_core', core_sources,
  objects : simd_objects,
  include_directories : [core_inc, include_directories('src')],
  dependencies : m_dep,
  gnu_symbol_visibility : 'hidden',
  c_args : core_args,
  pic : true,
  install : false)

# In the wheel the file is libmarschner.so.1 itself: a wheel holds no symlinks, and
# the extension asks for the soname.
lib_version = python_package ? {} : {'version' : meson.project_version()}
libmarschner = library('marschner',
  kwargs : lib_version,
  link_whole : core_static,
  include_directories : core_inc, # also puts include/ into the uninstalled .pc
  dependencies : m_dep,
  soversion : '1',
  install_dir : lib_install_dir,
  link_args : ['-Wl,--version-script=' + version_script],
  link_depends : files('src/libmarschner.map'),
  install : true)

install_headers(
  'include/marschner/marschner.h',
  'include/marschner/export.h',
  'include/marschner/version.h',
  'include/marschner/result.h',
  'include/marschner/params.h',
  'include/marschner/model.h',
  'include/marschner/eval.h',
  'include/marschner/gradient.h',
  'include/marschner/plan.h',
  'include/marschner/table.h',
  'include/marschner/sample.h',
  subdir : 'marschner')

marschner_dep = declare_dependency(
  link_with : libmarschner,
  include_directories : core_inc)

# For tests of internal pieces: the same objects, with the private headers.
marschner_internal_dep = declare_dependency(
  link_with : core_static,
  include_directories : [core_inc, include_directories('src')],
  dependencies : m_dep)

pkg = import('pkgconfig')
pkg.generate(libmarschner,
  name : 'marschner',
  filebase : 'marschner',
  description : 'Light scattering from human hair fibers (Marschner et al. 2003)')
