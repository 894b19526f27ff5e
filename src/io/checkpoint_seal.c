/* The seal of a checkpoint (io/checkpoint_private.h): its whole-file
 * length and checksums, written into the HDF5 user block once the file is
 * closed and checked before HDF5 reads anything. */
#define _POSIX_C_SOURCE 200809L

#include "io/checkpoint_private.h"

#include "io/fsutil.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the seal: whole-file length and checksums, outside HDF5 ----------- *
 *
 * The HDF5 file is created with a user block of FT_SEAL_BYTES at its start
 * (HDF5 and its tools skip it). Once the file is closed the block gets a
 * text header, padded with NUL:
 *
 *     flaptrim-checkpoint 1          magic and format version
 *     bytes 14215                    total file length
 *     crc32 1a2b3c4d                 CRC-32 of every byte after the block
 *     item uhat 8192 1920 89abcdef   per array: file offset and length of
 *     ...                            its chunks, CRC-32 of those bytes
 *     header 5a5a5a5a                CRC-32 of the lines above
 *
 * Reading checks it before HDF5 sees the file, so truncation and any
 * flipped byte are caught with a clear message naming the damaged arrays
 * (from the item lines), and HDF5's own error paths on corrupt metadata
 * (which leak memory in 1.10) are never taken for a damaged checkpoint. */

static const char kSealMagic[] = "flaptrim-checkpoint";

/* CRC-32 of `len` bytes of `fp` from `offset` (len SIZE_MAX: to the end);
 * *n gets the count read. False on a seek or read error. */
static bool crc_range(FILE *fp, unsigned long long offset, size_t len, uint32_t *crc, size_t *n)
{
    ft_crc32 c;
    ft_crc32_init(&c);
    *n = 0;
    if (offset > (unsigned long long)LONG_MAX || fseek(fp, (long)offset, SEEK_SET) != 0)
        return false;
    unsigned char buf[1 << 15];
    while (*n < len) {
        size_t want = len - *n < sizeof buf ? len - *n : sizeof buf;
        size_t got = fread(buf, 1, want, fp);
        ft_crc32_update(&c, buf, got);
        *n += got;
        if (got < want)
            break;
    }
    *crc = ft_crc32_value(&c);
    return !ferror(fp);
}

static uint32_t crc_text(const char *s, size_t n)
{
    ft_crc32 c;
    ft_crc32_init(&c);
    ft_crc32_update(&c, s, n);
    return ft_crc32_value(&c);
}

/* Write the seal into the user block of the finished temporary `tmp`. */
ft_status ft_ckpt_seal_file(const char *tmp, const char *path, const ft_seal_region *reg,
                            size_t nreg, ft_error *err)
{
    FILE *fp = fopen(tmp, "r+b");
    if (!fp)
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot reopen '%s' to seal it: %s",
                               tmp, ft_describe_errno(errno).text);
    char head[FT_SEAL_BYTES];
    memset(head, 0, sizeof head);
    uint32_t crc = 0;
    size_t rest = 0, n = 0;
    bool ok = crc_range(fp, FT_SEAL_BYTES, SIZE_MAX, &crc, &rest);
    if (ok)
        n = (size_t)snprintf(head, sizeof head, "%s %d\nbytes %zu\ncrc32 %08lx\n", kSealMagic,
                             FT_CKPT_FORMAT_VERSION, rest + FT_SEAL_BYTES, (unsigned long)crc);
    const size_t room = sizeof head - 32; /* keep space for the header line */
    for (size_t i = 0; ok && i < nreg && i < FT_SEAL_MAX_ITEMS; i++) {
        uint32_t rc = 0;
        size_t got = 0;
        size_t len = (size_t)(reg[i].hi - reg[i].lo);
        ok = crc_range(fp, reg[i].lo, len, &rc, &got) && got == len;
        char line[160];
        int k = snprintf(line, sizeof line, "item %s %llu %zu %08lx\n", reg[i].name, reg[i].lo,
                         len, (unsigned long)rc);
        if (!ok || k < 0 || n + (size_t)k > room)
            break; /* no room: the remaining arrays are simply not listed */
        memcpy(head + n, line, (size_t)k);
        n += (size_t)k;
    }
    if (ok) {
        snprintf(head + n, sizeof head - n, "header %08lx\n", (unsigned long)crc_text(head, n));
        ok = fseek(fp, 0, SEEK_SET) == 0 && fwrite(head, 1, sizeof head, fp) == sizeof head;
    }
    int e = errno;
    if (fclose(fp) != 0 && ok) {
        ok = false;
        e = errno;
    }
    if (!ok)
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot seal '%s': %s", tmp,
                               ft_describe_errno(e).text);
    return FT_OK;
}

/* The seal as read back. */
typedef struct {
    int version;
    size_t bytes;
    unsigned long crc;
    size_t nitems;
    ft_seal_region items[FT_SEAL_MAX_ITEMS];
    unsigned long item_crc[FT_SEAL_MAX_ITEMS];
    size_t item_len[FT_SEAL_MAX_ITEMS];
} seal_info;

/* Copy the line at *p (without its '\n') into buf; advance *p past it. */
static bool next_line(const char **p, const char *end, char *buf, size_t cap)
{
    const char *nl = memchr(*p, '\n', (size_t)(end - *p));
    if (!nl || (size_t)(nl - *p) >= cap)
        return false;
    memcpy(buf, *p, (size_t)(nl - *p));
    buf[nl - *p] = '\0';
    *p = nl + 1;
    return true;
}

/* Parse a complete header block; false if it is not one. */
static bool parse_seal(const char *head, size_t len, seal_info *si)
{
    const char *p = head, *end = head + len;
    char line[192];
    int used = 0;
    memset(si, 0, sizeof *si);
    if (!next_line(&p, end, line, sizeof line) ||
        sscanf(line, "flaptrim-checkpoint %d%n", &si->version, &used) != 1 ||
        line[used] != '\0')
        return false;
    if (!next_line(&p, end, line, sizeof line) ||
        sscanf(line, "bytes %zu%n", &si->bytes, &used) != 1 || line[used] != '\0')
        return false;
    if (!next_line(&p, end, line, sizeof line) ||
        sscanf(line, "crc32 %8lx%n", &si->crc, &used) != 1 || line[used] != '\0')
        return false;
    for (;;) {
        const char *at = p;
        if (!next_line(&p, end, line, sizeof line))
            return false;
        unsigned long hcrc = 0;
        if (sscanf(line, "header %8lx%n", &hcrc, &used) == 1 && line[used] == '\0') {
            if (hcrc != crc_text(head, (size_t)(at - head)))
                return false;
            for (const char *q = p; q < end; q++)
                if (*q != '\0')
                    return false;
            return true;
        }
        if (si->nitems == FT_SEAL_MAX_ITEMS)
            return false;
        ft_seal_region *r = &si->items[si->nitems];
        size_t ilen = 0;
        if (sscanf(line, "item %63s %llu %zu %8lx%n", r->name, &r->lo, &ilen,
                   &si->item_crc[si->nitems], &used) != 4 ||
            line[used] != '\0')
            return false;
        r->hi = r->lo + ilen;
        si->item_len[si->nitems] = ilen;
        si->nitems++;
    }
}

/* Append "'a', 'b'" (the arrays for which `bad(i)` holds) to buf. */
static void list_items(char *buf, size_t cap, const seal_info *si, const bool *bad)
{
    size_t n = strlen(buf);
    int count = 0;
    for (size_t i = 0; i < si->nitems && n < cap; i++) {
        if (!bad[i])
            continue;
        int k = snprintf(buf + n, cap - n, "%s'%s'", count++ ? ", " : "", si->items[i].name);
        if (k < 0)
            break;
        n += (size_t)k;
    }
}

/* Check the seal of `path` (FT_EIO if unreadable, FT_EPARSE otherwise). */
ft_status ft_ckpt_check_seal(const char *path, ft_error *err)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot open checkpoint: %s",
                               ft_describe_errno(errno).text);
    seal_info *si = malloc(sizeof *si);
    if (!si) {
        fclose(fp);
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    }
    char head[FT_SEAL_BYTES];
    size_t got = fread(head, 1, sizeof head, fp);
    size_t magic_len = sizeof kSealMagic - 1;
    ft_status st = FT_OK;
    bool parsed = got > 0 && parse_seal(head, got, si);
    if (ferror(fp))
        st = ft_error_set_at(err, FT_EIO, path, 0, NULL, "read error");
    else if (got == 0)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                             "empty file: not a flaptrim checkpoint");
    else if (got < magic_len + 1 || memcmp(head, kSealMagic, magic_len) != 0 ||
             head[magic_len] != ' ')
        st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                             "not a flaptrim checkpoint (no \"%s\" header)", kSealMagic);
    else if (got < sizeof head)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                             "checkpoint is truncated (%zu bytes, shorter than its header)", got);
    else if (!parsed)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                             "checkpoint header is corrupt (its checksum or format is wrong)");
    else if (si->version < 1 || si->version > FT_CKPT_FORMAT_VERSION)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                             "checkpoint format version %d is not supported by this program "
                             "(it reads 1 to %d)",
                             si->version, FT_CKPT_FORMAT_VERSION);
    uint32_t crc = 0;
    size_t rest = 0;
    if (st == FT_OK && !crc_range(fp, FT_SEAL_BYTES, SIZE_MAX, &crc, &rest))
        st = ft_error_set_at(err, FT_EIO, path, 0, NULL, "read error");
    size_t size = rest + FT_SEAL_BYTES;
    if (st == FT_OK && (size != si->bytes || crc != si->crc)) {
        /* Say which arrays are hit: cut off, or bytes changed. */
        bool bad[FT_SEAL_MAX_ITEMS] = {false};
        bool any = false;
        for (size_t i = 0; i < si->nitems; i++) {
            uint32_t ic = 0;
            size_t n = 0;
            bad[i] = !crc_range(fp, si->items[i].lo, si->item_len[i], &ic, &n) ||
                     n != si->item_len[i] || ic != si->item_crc[i];
            any = any || bad[i];
        }
        char which[512];
        snprintf(which, sizeof which, "%s", any ? "; damaged: " : "");
        if (any)
            list_items(which, sizeof which, si, bad);
        else
            snprintf(which, sizeof which, "; the damage is in the file structure, not in an array");
        if (size < si->bytes)
            st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                                 "checkpoint is truncated: %zu bytes, it should have %zu%s", size,
                                 si->bytes, which);
        else if (size > si->bytes)
            st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                                 "checkpoint has %zu bytes, it should have %zu (appended to?)",
                                 size, si->bytes);
        else
            st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                                 "checksum mismatch (stored crc32 %08lx, file gives %08lx): the "
                                 "checkpoint is corrupt%s",
                                 si->crc, (unsigned long)crc, which);
    }
    free(si);
    fclose(fp);
    return st;
}
