/* libmarschner: symbol visibility for the public API. */
#ifndef MARSCHNER_EXPORT_H
#define MARSCHNER_EXPORT_H

/* Everything public is marked MARSCHNER_API; the library is built with hidden
 * visibility and a version script, so nothing else is exported. */
#if defined(_WIN32) && defined(MARSCHNER_BUILDING_LIBRARY)
#  define MARSCHNER_API __declspec(dllexport)
#elif defined(_WIN32)
#  define MARSCHNER_API
#elif defined(__GNUC__) && __GNUC__ >= 4
#  define MARSCHNER_API __attribute__((visibility("default")))
#else
#  define MARSCHNER_API
#endif

#ifdef __cplusplus
#  define MARSCHNER_EXTERN_C_BEGIN extern "C" {
#  define MARSCHNER_EXTERN_C_END }
#else
#  define MARSCHNER_EXTERN_C_BEGIN
#  define MARSCHNER_EXTERN_C_END
#endif

#endif /* MARSCHNER_EXPORT_H */
