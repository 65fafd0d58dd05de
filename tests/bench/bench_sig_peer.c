/**
 * @file bench_sig_peer.c
 * @brief Peer of the ECU's signature check in make bench: the well-kept
 *        portable verifier the security issue asks for, Mbed TLS (2.28 LTS,
 *        Debian's source package, unmodified), verifying an ECDSA P-256
 *        signature of the built-in calibration on the Cortex-M4 with its
 *        restartable ECC (MBEDTLS_ECP_RESTARTABLE, mbedtls_ecp_set_max_ops):
 *        the only way a long verification can share a cooperative 1 ms task.
 *
 * Windows counted by tools/m4_icount (tests/bench/bench_sig_peer.sh):
 *   hash    SHA-256 of the 235,980-byte built-in calibration (one window)
 *   setup   curve and public-key load
 *   verify  every call of mbedtls_ecdsa_read_signature_restartable until it
 *           stops returning MBEDTLS_ERR_ECP_IN_PROGRESS; with
 *           BENCH_MAX_OPS = 0 the whole verification is one window, with the
 *           smallest budget (1) each window is the largest piece of work the
 *           library cannot interrupt.
 * Then the same with one bit of the hash flipped: must be refused.
 * Prints "sig_peer: max_ops N steps S good RET tampered RET heap H".
 *
 * The inputs (public key, DER signature of the blob) come from
 * BENCH_SIG_PEER_DATA, a header the script writes with OpenSSL at run time.
 * Mbed TLS allocates its bignums; here from a static arena
 * (MBEDTLS_MEMORY_BUFFER_ALLOC_C), whose peak use is printed.
 */
#include <stdio.h>
#include <string.h>

#include "mbedtls/ecdsa.h"
#include "mbedtls/memory_buffer_alloc.h"
#include "mbedtls/sha256.h"

#include "tfm_default_calibration.h"
#include "tfm_icount_marker.h"
#include BENCH_SIG_PEER_DATA

TFM_ICOUNT_MARKERS(hash)
TFM_ICOUNT_MARKERS(setup)
TFM_ICOUNT_MARKERS(verify)

#ifndef BENCH_MAX_OPS
#define BENCH_MAX_OPS 0u
#endif

static unsigned char g_arena[16384];

/* One verification of SIG over hash h; returns Mbed TLS's result, *steps the calls. */
static int verify(const unsigned char h[32], unsigned *steps)
{
    mbedtls_ecdsa_context key;
    mbedtls_ecdsa_restart_ctx rs;
    int ret;
    mbedtls_ecdsa_init(&key);
    mbedtls_ecdsa_restart_init(&rs);
    tfm_icount_begin_setup();
    ret = mbedtls_ecp_group_load(&key.grp, MBEDTLS_ECP_DP_SECP256R1);
    if (ret == 0) {
        ret = mbedtls_ecp_point_read_binary(&key.grp, &key.Q, k_pub, sizeof k_pub);
    }
    tfm_icount_end_setup();
    *steps = 0u;
    while (ret == 0 || ret == MBEDTLS_ERR_ECP_IN_PROGRESS) {
        tfm_icount_begin_verify();
        ret = mbedtls_ecdsa_read_signature_restartable(&key, h, 32u, k_sig, sizeof k_sig, &rs);
        tfm_icount_end_verify();
        (*steps)++;
        if (ret != MBEDTLS_ERR_ECP_IN_PROGRESS) {
            break;
        }
    }
    mbedtls_ecdsa_restart_free(&rs);
    mbedtls_ecdsa_free(&key);
    return ret;
}

int main(void)
{
    unsigned char h[32];
    unsigned steps = 0u;
    unsigned steps_bad = 0u;
    size_t heap_max = 0u;
    size_t heap_blocks = 0u;
    int good;
    int bad;
    mbedtls_memory_buffer_alloc_init(g_arena, sizeof g_arena);
    mbedtls_ecp_set_max_ops(BENCH_MAX_OPS);

    tfm_icount_begin_hash();
    good = mbedtls_sha256_ret(tfm_default_calibration, TFM_DEFAULT_CALIBRATION_SIZE, h, 0);
    tfm_icount_end_hash();
    if (good != 0 || memcmp(h, k_hash, sizeof h) != 0) {
        printf("sig_peer: SHA-256 of the calibration differs from OpenSSL's\n");
        return 1;
    }
    good = verify(h, &steps);
    h[0] ^= 1u;
    bad = verify(h, &steps_bad);
    mbedtls_memory_buffer_alloc_max_get(&heap_max, &heap_blocks);
    printf("sig_peer: max_ops %u steps %u good %d tampered %d heap %u\n", (unsigned)BENCH_MAX_OPS, steps, good, bad,
           (unsigned)heap_max);
    return (good == 0 && bad == MBEDTLS_ERR_ECP_VERIFY_FAILED) ? 0 : 1;
}
