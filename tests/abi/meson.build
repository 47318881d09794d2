# The ABI, proven: exported symbols against the version script and the headers,
# and the whole ABI against the baseline committed in abi/.
python3 = find_program('python3')
readelf = find_program('readelf', required : false)
public_headers_dir = meson.project_source_root() / 'libmarschner/include/marschner'

# The SONAME follows soversion in libmarschner/meson.build.
expected_soname = 'libmarschner.so.1'

if readelf.found()
  test('exported-symbols', python3,
    args : [files('check_symbols.py'),
            '--library', libmarschner,
            '--version-script', meson.project_source_root() / 'libmarschner/src/libmarschner.map',
            '--headers', public_headers_dir,
            '--soname', expected_soname],
    suite : 'abi')
else
  message('readelf not found: the exported-symbols test is not registered')
endif

abidw = find_program('abidw', required : get_option('abi_check'))
abidiff = find_program('abidiff', required : get_option('abi_check'))
if abidw.found() and abidiff.found() and readelf.found()
  test('abi-baseline', python3,
    args : [files('abi_baseline.py'), 'check',
            '--library', libmarschner,
            '--headers', public_headers_dir,
            '--baseline-dir', meson.project_source_root() / 'abi'],
    suite : 'abi')
endif
