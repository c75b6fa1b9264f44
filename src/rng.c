/* rng.c: the known-answer check of the Philox generator (see rng.h for the streams). */
#include "rng.h"

/* Random123's kat_vectors: philox4x32-10 of counter 0, key 0. */
int dg_rng_selftest(void) {
  static const uint32_t want[4] = {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u};
  philox4x32_ctr_t c = {{0, 0, 0, 0}};
  philox4x32_key_t k = {{0, 0}};
  philox4x32_ctr_t o = philox4x32(c, k);
  for (int i = 0; i < 4; i++)
    if (o.v[i] != want[i]) return 1;
  return 0;
}
