/* What a checkpoint item is (io/checkpoint_private.h): the rule for its
 * name and its kinds, as stored in the "kind" attribute and as told in
 * messages. */
#include "io/checkpoint_private.h"

#include <string.h>

bool ft_ckpt_valid_name(const char *s)
{
    if (!s || !s[0] || strlen(s) > FT_CKPT_NAME_MAX)
        return false;
    for (size_t i = 0; s[i]; i++) {
        char c = s[i];
        bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' ||
                  (i > 0 && c >= '0' && c <= '9');
        if (!ok)
            return false;
    }
    return true;
}

static const char *const kKindNames[] = {"double", "int64", "real_array", "complex_array"};

const char *ft_ckpt_kind_name(ft_ckpt_item_kind k)
{
    return kKindNames[k];
}

ft_ckpt_item_kind ft_ckpt_kind_from_name(const char *s)
{
    for (int k = 0; k < 4; k++)
        if (strcmp(s, kKindNames[k]) == 0)
            return (ft_ckpt_item_kind)k;
    return FT_CKPT_ITEM_BAD;
}

const char *ft_ckpt_kind_text(ft_ckpt_item_kind k)
{
    switch (k) {
    case FT_CKPT_ITEM_DOUBLE:
        return "a double scalar";
    case FT_CKPT_ITEM_INT64:
        return "an int64 scalar";
    case FT_CKPT_ITEM_REAL:
        return "a real array";
    case FT_CKPT_ITEM_COMPLEX:
        return "a complex array";
    default:
        return "an unknown item";
    }
}
