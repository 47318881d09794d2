# The package as the wheel holds it: its Python files, the version module, the
# cffi extension and, beside it, libmarschner.so.1 (lib_install_dir), found
# through the extension's run path $ORIGIN.
package_sources = files(
  'src/marschner/__init__.py',
  'src/marschner/__main__.py',
  'src/marschner/_arrays.py',
  'src/marschner/_bundled.py',
  'src/marschner/_handle.py',
  'src/marschner/_library.py',
  'src/marschner/_native.pyi',
  'src/marschner/_outputs.py',
  'src/marschner/baked.py',
  'src/marschner/cli.py',
  'src/marschner/enums.py',
  'src/marschner/errors.py',
  'src/marschner/hairfile.py',
  'src/marschner/mitsuba.py',
  'src/marschner/model.py',
  'src/marschner/params.py',
  'src/marschner/plan.py',
  'src/marschner/table.py',
  'src/marschner/tablefile.py',
  'src/marschner/py.typed',
)
picture_sources = files(
  'src/marschner/pictures/__init__.py',
  'src/marschner/pictures/imagefile.py',
  'src/marschner/pictures/lobes.py',
  'src/marschner/pictures/plots.py',
  'src/marschner/pictures/render.py',
  'src/marschner/pictures/swatch.py',
)
py.install_sources(package_sources, subdir : 'marschner')
py.install_sources(picture_sources, subdir : 'marschner/pictures')

version_module = configure_file(
  input : 'src/marschner/_version.py.in',
  output : '_version.py',
  configuration : {'VERSION' : meson.project_version()})
py.install_sources(version_module, subdir : 'marschner')

# cffi writes the extension's C source from ffi/declarations.h; the C compiler
# then checks every declaration against <marschner/marschner.h>.
native_source = custom_target('marschner-native-source',
  input : ['ffi/emit.py', 'ffi/declarations.h'],
  output : '_native.c',
  command : [py, '@INPUT0@', '@INPUT1@', '@OUTPUT@'])

py.extension_module('_native', native_source,
  dependencies : [marschner_dep, py.dependency()],
  subdir : 'marschner',
  install_rpath : '$ORIGIN',
  # cffi's generated code is not written for -Wpedantic.
  override_options : ['warning_level=1'],
  install : true)
