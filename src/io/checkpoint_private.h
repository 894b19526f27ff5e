/* io/checkpoint_private.h — private to io/checkpoint_*.c: what an item is
 * (its name and kind, checkpoint_item.c) and the seal (checkpoint_seal.c),
 * shared by the writer (checkpoint_write.c) and the reader
 * (checkpoint_read.c). */
#ifndef FT_IO_CHECKPOINT_PRIVATE_H
#define FT_IO_CHECKPOINT_PRIVATE_H

#include "io/checkpoint.h"

#include <stdbool.h>
#include <stddef.h>

/* Item kinds, stored in the "kind" attribute. */
typedef enum {
    FT_CKPT_ITEM_DOUBLE,
    FT_CKPT_ITEM_INT64,
    FT_CKPT_ITEM_REAL,
    FT_CKPT_ITEM_COMPLEX,
    FT_CKPT_ITEM_BAD
} ft_ckpt_item_kind;

/* [A-Za-z_][A-Za-z0-9_]*, at most FT_CKPT_NAME_MAX characters. */
bool ft_ckpt_valid_name(const char *s);
/* The "kind" attribute's value for `k`, and back (FT_CKPT_ITEM_BAD if none). */
const char *ft_ckpt_kind_name(ft_ckpt_item_kind k);
ft_ckpt_item_kind ft_ckpt_kind_from_name(const char *s);
/* "a double scalar", ..., for messages. */
const char *ft_ckpt_kind_text(ft_ckpt_item_kind k);

/* ---- the seal ----------------------------------------------------------- */

/* The user block at the start of the file that holds the seal, and the
 * most arrays it lists. */
enum { FT_SEAL_BYTES = 4096, FT_SEAL_MAX_ITEMS = 48 };

/* Where an array's chunks lie in the file: absolute offsets [lo, hi). */
typedef struct {
    char name[FT_CKPT_NAME_MAX + 1];
    unsigned long long lo, hi;
} ft_seal_region;

/* Write the seal into the user block of the finished temporary `tmp`
 * (`path` is the checkpoint it becomes, for messages). */
ft_status ft_ckpt_seal_file(const char *tmp, const char *path, const ft_seal_region *reg,
                            size_t nreg, ft_error *err);

/* Check the seal of `path` (FT_EIO if unreadable, FT_EPARSE otherwise). */
ft_status ft_ckpt_check_seal(const char *path, ft_error *err);

#endif
