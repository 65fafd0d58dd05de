/**
 * @file bench_sig_peer_mbedtls.h
 * @brief Mbed TLS 2.28 configuration of the signature peer
 *        (tests/bench/bench_sig_peer.c): ECDSA verification over NIST P-256
 *        with SHA-256, restartable ECC, the library's fast P-256 reduction
 *        and its Thumb-2 multiply-accumulate assembly, bignums from a static
 *        arena. Nothing else of the library is built.
 */
#ifndef BENCH_SIG_PEER_MBEDTLS_H
#define BENCH_SIG_PEER_MBEDTLS_H

#define MBEDTLS_HAVE_ASM
#define MBEDTLS_BIGNUM_C
#define MBEDTLS_ECP_C
#define MBEDTLS_ECP_DP_SECP256R1_ENABLED
#define MBEDTLS_ECP_NIST_OPTIM
#define MBEDTLS_ECP_RESTARTABLE
#define MBEDTLS_ECDH_LEGACY_CONTEXT   /* required by MBEDTLS_ECP_RESTARTABLE in 2.28 */
#define MBEDTLS_ECP_NO_INTERNAL_RNG   /* verification needs no random numbers */
#define MBEDTLS_ECDSA_C
#define MBEDTLS_ASN1_PARSE_C
#define MBEDTLS_ASN1_WRITE_C
#define MBEDTLS_SHA256_C
#define MBEDTLS_PLATFORM_C
#define MBEDTLS_PLATFORM_MEMORY
#define MBEDTLS_MEMORY_BUFFER_ALLOC_C
#define MBEDTLS_MEMORY_DEBUG          /* peak arena use */

#include "mbedtls/check_config.h"

#endif /* BENCH_SIG_PEER_MBEDTLS_H */
