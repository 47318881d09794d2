/* The one size rule of the structs that begin with their size, as params.h states
 * it: every size from the struct's first released size to this library's sizeof
 * is accepted, and a field is read (or, in an info struct, written) only when the
 * caller's size covers it whole. Internal. */
#ifndef MARSCHNER_STRUCT_SIZE_H
#define MARSCHNER_STRUCT_SIZE_H

#include <stddef.h>

/* Where a field of `type` ends: the bytes a caller's size must cover to give it. */
#define FIELD_END(type, field) (offsetof(type, field) + sizeof(((type *)0)->field))

typedef struct struct_layout {
    size_t first;             /* the first release's size: the smallest accepted */
    size_t own;               /* this library's sizeof: the largest accepted */
    const size_t *field_ends; /* FIELD_END of every field after `size`, in struct order */
    size_t field_count;
    /* A released sizeof whose compiler padding a later release filled with a field
     * (0 if none), read as that release's struct of padded_fields bytes. */
    size_t padded_size, padded_fields;
} struct_layout;

/* The bytes of a caller's struct of `size` that the library reads or writes: the
 * end of the last field that size covers whole (its leading `size` at least);
 * 0 when the size is refused (MARSCHNER_ERROR_STRUCT_SIZE). */
static inline size_t struct_fields_covered(const struct_layout *layout, size_t size)
{
    if (size < layout->first || size > layout->own) return 0;
    if (layout->padded_size && size == layout->padded_size) return layout->padded_fields;
    size_t covered = sizeof(size_t);
    for (size_t k = 0; k < layout->field_count; ++k)
        if (layout->field_ends[k] <= size) covered = layout->field_ends[k];
    return covered;
}

#endif /* MARSCHNER_STRUCT_SIZE_H */
