/* Where the install puts what the tools' help names (docs/, examples/, data/):
 * MARSCHNER_SHARE_DIR, the prefix's share/marschner, is set by tools/meson.build. */
#ifndef MARSCHNER_TOOLS_SHARE_DIR_H
#define MARSCHNER_TOOLS_SHARE_DIR_H

#ifndef MARSCHNER_SHARE_DIR
#error "MARSCHNER_SHARE_DIR is set by tools/meson.build (share_dir_dep)"
#endif

/* The last line of every tool's --help. */
#define MARSCHNER_SHARE_NOTE                                                        \
    "docs/, examples/ and data/ named here (the documents, the example scenes and the\n" \
    "bundled table data/brown-fiber.csv) are installed in " MARSCHNER_SHARE_DIR "\n"

#endif
