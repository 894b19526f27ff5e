/* io/hash.h — private: the checksums and the hash of the io/ layer,
 * CRC-32 (zlib's), which seals checkpoints, and 64-bit FNV-1a, which
 * identifies a case (case/case_hash.c). Pure byte arithmetic: no HDF5, no
 * files (io/checkpoint_hash.c). */
#ifndef FT_IO_HASH_H
#define FT_IO_HASH_H

#include <stddef.h>
#include <stdint.h>

/* CRC-32 as in zlib / PNG / gzip (reflected polynomial 0xEDB88320,
 * initial and final XOR 0xFFFFFFFF): "123456789" gives 0xCBF43926. The
 * tables (8 KiB) live in the object: no global state. */
typedef struct ft_crc32 {
    uint32_t table[8][256];
    uint32_t state;
} ft_crc32;

void ft_crc32_init(ft_crc32 *c);
void ft_crc32_update(ft_crc32 *c, const void *data, size_t len);
uint32_t ft_crc32_value(const ft_crc32 *c);

/* Feed `n` 8-byte values (doubles or int64s) to the CRC as little-endian
 * bytes, whatever the host's byte order. */
void ft_crc32_update_le64(ft_crc32 *c, const void *values, size_t n);

/* 64-bit FNV-1a, to turn a case's defining text into the case_hash:
 *   h = ft_ckpt_hash(FT_CKPT_HASH_INIT, text, strlen(text)); */
#define FT_CKPT_HASH_INIT UINT64_C(0xcbf29ce484222325)
uint64_t ft_ckpt_hash(uint64_t h, const void *data, size_t len);

#endif
