/* CRC-32 and FNV-1a (io/hash.h). */
#include "io/hash.h"

#include <stdbool.h>
#include <string.h>

/* Table-driven, eight bytes per step ("slicing-by-8"): table[0] is the
 * classic byte table, table[k][n] the CRC of byte n followed by k zeros.
 * Bytes are assembled into words explicitly, so the result does not depend
 * on the host's byte order. */
void ft_crc32_init(ft_crc32 *c)
{
    for (uint32_t n = 0; n < 256; n++) {
        uint32_t v = n;
        for (int k = 0; k < 8; k++)
            v = (v & 1u) ? 0xEDB88320u ^ (v >> 1) : v >> 1;
        c->table[0][n] = v;
    }
    for (uint32_t n = 0; n < 256; n++)
        for (int k = 1; k < 8; k++)
            c->table[k][n] = (c->table[k - 1][n] >> 8) ^ c->table[0][c->table[k - 1][n] & 0xFFu];
    c->state = 0xFFFFFFFFu;
}

void ft_crc32_update(ft_crc32 *c, const void *data, size_t len)
{
    const unsigned char *p = data;
    uint32_t(*t)[256] = c->table;
    uint32_t crc = c->state;
    for (; len >= 8; p += 8, len -= 8) {
        uint32_t lo = crc ^ ((uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
                             (uint32_t)p[3] << 24);
        uint32_t hi = (uint32_t)p[4] | (uint32_t)p[5] << 8 | (uint32_t)p[6] << 16 |
                      (uint32_t)p[7] << 24;
        crc = t[7][lo & 0xFFu] ^ t[6][(lo >> 8) & 0xFFu] ^ t[5][(lo >> 16) & 0xFFu] ^
              t[4][lo >> 24] ^ t[3][hi & 0xFFu] ^ t[2][(hi >> 8) & 0xFFu] ^
              t[1][(hi >> 16) & 0xFFu] ^ t[0][hi >> 24];
    }
    for (; len > 0; p++, len--)
        crc = t[0][(crc ^ *p) & 0xFFu] ^ (crc >> 8);
    c->state = crc;
}

uint32_t ft_crc32_value(const ft_crc32 *c)
{
    return c->state ^ 0xFFFFFFFFu;
}

uint64_t ft_ckpt_hash(uint64_t h, const void *data, size_t len)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < len; i++) {
        h ^= p[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}

static bool host_is_little_endian(void)
{
    const uint16_t probe = 1;
    unsigned char b;
    memcpy(&b, &probe, 1);
    return b == 1;
}

/* Feed `n` 8-byte values (doubles or int64s) to the CRC as little-endian
 * bytes, whatever the host's byte order. */
void ft_crc32_update_le64(ft_crc32 *c, const void *values, size_t n)
{
    if (host_is_little_endian()) {
        ft_crc32_update(c, values, n * 8);
        return;
    }
    const unsigned char *p = values;
    unsigned char le[8];
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        memcpy(&u, p + 8 * i, 8);
        for (int b = 0; b < 8; b++)
            le[b] = (unsigned char)(u >> (8 * b));
        ft_crc32_update(c, le, 8);
    }
}
