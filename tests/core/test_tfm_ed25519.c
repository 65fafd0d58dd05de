/* Tests of core/tfm_sha512.c and core/tfm_ed25519.c: the FIPS 180-4 "abc"
 * example, SHA-512 of random inputs against Debian's OpenSSL (`openssl dgst
 * -sha512`); Ed25519 test vectors 1 and 2 of RFC 8032 sec. 7.1; signatures
 * made by OpenSSL (`openssl pkeyutl -sign -rawin`, fresh keys) on random
 * messages, each verified, then refused after one changed bit in the
 * message, R, S or the key; S + L (non-canonical) and a key that is no point
 * refused; the sliced verifier takes exactly TFM_ED25519_STEPS steps; and
 * against libsodium (Debian's libsodium-dev, a second well-kept verifier):
 * keys and R of small order (forgeries the cofactorless equation alone
 * accepts) and thousands of corrupted signatures, both verifiers agreeing
 * on every one. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include <sodium.h>

#include "tfm_ed25519.h"
#include "tfm_sha512.h"

static void hex(const char *s, uint8_t *out, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        unsigned v;
        assert_int_equal(sscanf(&s[2 * i], "%2x", &v), 1);
        out[i] = (uint8_t)v;
    }
}

static uint32_t g_rng = 0x9E3779B9u;
static uint32_t rnd(void)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 17;
    g_rng ^= g_rng << 5;
    return g_rng;
}

static char g_dir[] = "/tmp/tfm_ed_XXXXXX";

static int setup(void **state)
{
    (void)state;
    return (mkdtemp(g_dir) != NULL) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[64];
    snprintf(cmd, sizeof cmd, "rm -rf %s", g_dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void write_file(const char *path, const uint8_t *d, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(d, 1, n, f), n);
    fclose(f);
}

static size_t run_read(const char *cmd, uint8_t *out, size_t cap)
{
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, cap, p);
    assert_int_equal(pclose(p), 0);
    return n;
}

static void sha512_abc(void **state)
{
    (void)state;
    uint8_t want[64], got[64];
    tfm_sha512_t s;
    hex("ddaf35a193617abacc417349ae20413112e6fa4e89a97ea20a9eeee64b55d39a"
        "2192992a274fc1a836ba3c23a3feebbd454d4423643ce80e2a9ac94fa54ca49f", want, 64);
    tfm_sha512_init(&s);
    tfm_sha512_update(&s, (const uint8_t *)"abc", 3u);
    tfm_sha512_final(&s, got);
    assert_memory_equal(got, want, 64);
}

static void sha512_openssl(void **state)
{
    (void)state;
    char path[64], cmd[160];
    snprintf(path, sizeof path, "%s/m", g_dir);
    static uint8_t msg[1200];
    for (int n = 0; n < 40; n++) {
        const uint32_t len = (n < 4) ? (uint32_t)(111 + n * 8) : rnd() % 1200u; /* the padding edges 111..135 */
        for (uint32_t i = 0; i < len; i++) msg[i] = (uint8_t)rnd();
        write_file(path, msg, len);
        snprintf(cmd, sizeof cmd, "openssl dgst -sha512 -binary %s", path);
        uint8_t want[64], got[64];
        assert_int_equal(run_read(cmd, want, 64), 64);
        tfm_sha512_t s;
        tfm_sha512_init(&s);
        uint32_t done = 0;
        while (done < len) { /* uneven slices */
            uint32_t k = 1u + rnd() % 300u;
            if (k > len - done) k = len - done;
            tfm_sha512_update(&s, &msg[done], k);
            done += k;
        }
        tfm_sha512_final(&s, got);
        assert_memory_equal(got, want, 64);
    }
}

static void rfc8032_vectors(void **state)
{
    (void)state;
    uint8_t pub[32], sig[64], m = 0x72;
    hex("d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a", pub, 32);
    hex("e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bacc61e39701cf9b46bd25bf5f0595bbe24655141438e7a100b", sig, 64);
    assert_int_equal(tfm_ed25519_verify(pub, sig, NULL, 0u), TFM_ED25519_VALID);
    assert_int_equal(tfm_ed25519_verify(pub, sig, &m, 1u), TFM_ED25519_INVALID);
    hex("3d4017c3e843895a92b70aa74d1b7ebc9c982ccf2ec4968cc0cd55f12af4660c", pub, 32);
    hex("92a009a9f0d4cab8720e820b5f642540a2b27b5416503f8fb3762223ebdb69da085ac1e43e15996e458f3613d0f11d8c387b2eaeb4302aeeb00d291612bb0c00", sig, 64);
    assert_int_equal(tfm_ed25519_verify(pub, sig, &m, 1u), TFM_ED25519_VALID);
    /* the sliced form: exactly TFM_ED25519_STEPS steps */
    tfm_ed25519_verify_t v;
    tfm_ed25519_verify_start(&v, pub, sig);
    tfm_ed25519_verify_update(&v, &m, 1u);
    uint32_t steps = 0;
    tfm_ed25519_result_t r;
    do {
        r = tfm_ed25519_verify_step(&v);
        steps++;
    } while (r == TFM_ED25519_BUSY && steps < 1000u);
    assert_int_equal(r, TFM_ED25519_VALID);
    assert_int_equal(steps, TFM_ED25519_STEPS);
    /* S + L: the same point, but not canonical */
    static const uint8_t l[32] = {0xED, 0xD3, 0xF5, 0x5C, 0x1A, 0x63, 0x12, 0x58, 0xD6, 0x9C, 0xF7, 0xA2,
                                  0xDE, 0xF9, 0xDE, 0x14, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x10};
    uint32_t c = 0;
    for (int i = 0; i < 32; i++) {
        c += (uint32_t)sig[32 + i] + l[i];
        sig[32 + i] = (uint8_t)c;
        c >>= 8;
    }
    assert_int_equal(tfm_ed25519_verify(pub, sig, &m, 1u), TFM_ED25519_INVALID);
    /* a key that is no point: y = 2 gives x^2 = 3 / (4d + 1), not a square */
    uint8_t bad[32] = {2};
    hex("92a009a9f0d4cab8720e820b5f642540a2b27b5416503f8fb3762223ebdb69da085ac1e43e15996e458f3613d0f11d8c387b2eaeb4302aeeb00d291612bb0c00", sig, 64);
    assert_int_equal(tfm_ed25519_verify(bad, sig, &m, 1u), TFM_ED25519_INVALID);
    /* y >= p (non-canonical encoding of y = 0) */
    memset(bad, 0xFF, 32);
    bad[0] = 0xED;
    bad[31] = 0x7F;
    assert_int_equal(tfm_ed25519_verify(bad, sig, &m, 1u), TFM_ED25519_INVALID);
}

static void openssl_signatures(void **state)
{
    (void)state;
    char key[96], msgp[96], cmd[400];
    snprintf(key, sizeof key, "%s/k.pem", g_dir);
    snprintf(msgp, sizeof msgp, "%s/m", g_dir);
    static uint8_t msg[700];
    for (int n = 0; n < 24; n++) {
        if (n % 6 == 0) { /* a fresh key every 6 messages */
            snprintf(cmd, sizeof cmd, "openssl genpkey -algorithm ed25519 -out %s 2>/dev/null", key);
            assert_int_equal(system(cmd), 0);
        }
        const uint32_t len = 1u + rnd() % 700u;
        for (uint32_t i = 0; i < len; i++) msg[i] = (uint8_t)rnd();
        write_file(msgp, msg, len);
        uint8_t sig[64], der[64], pub[32];
        snprintf(cmd, sizeof cmd, "openssl pkeyutl -sign -inkey %s -rawin -in %s", key, msgp);
        assert_int_equal(run_read(cmd, sig, 64), 64);
        snprintf(cmd, sizeof cmd, "openssl pkey -in %s -pubout -outform DER", key);
        assert_int_equal(run_read(cmd, der, 64), 44);
        memcpy(pub, &der[12], 32);
        assert_int_equal(tfm_ed25519_verify(pub, sig, msg, len), TFM_ED25519_VALID);
        const uint32_t b = rnd();
        msg[b % len] ^= (uint8_t)(1u << (b % 8u));
        assert_int_equal(tfm_ed25519_verify(pub, sig, msg, len), TFM_ED25519_INVALID);
        msg[b % len] ^= (uint8_t)(1u << (b % 8u));
        sig[b % 32u] ^= 0x04u; /* R */
        assert_int_equal(tfm_ed25519_verify(pub, sig, msg, len), TFM_ED25519_INVALID);
        sig[b % 32u] ^= 0x04u;
        sig[32u + (b % 31u)] ^= 0x01u; /* S (below the top byte: stays < L mostly) */
        assert_int_equal(tfm_ed25519_verify(pub, sig, msg, len), TFM_ED25519_INVALID);
        sig[32u + (b % 31u)] ^= 0x01u;
        pub[b % 31u] ^= 0x10u;
        assert_int_equal(tfm_ed25519_verify(pub, sig, msg, len), TFM_ED25519_INVALID);
    }
}

/* The eight points of small order, each as public key and as R with S = 0 and
 * with S = 1 (A = identity, R = identity, S = 0 satisfies [S]B = R + [k]A for
 * every message): refused, as by libsodium. */
static void small_order_refused(void **state)
{
    (void)state;
    static const char *const k_y[5] = {
        "0100000000000000000000000000000000000000000000000000000000000000",
        "ecffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff7f",
        "0000000000000000000000000000000000000000000000000000000000000000",
        "26e8958fc2b227b045c3f489f2ef98f0d5dfac05d3c63339b13802886d53fc05",
        "c7176a703d4dd84fba3c0b760d10670f2a2053fa2c39ccc64ec7fd7792ac037a"};
    uint8_t pk[32], sk[64], good_pub[32];
    crypto_sign_keypair(good_pub, sk);
    uint8_t msg[40];
    for (uint32_t i = 0; i < sizeof msg; i++) msg[i] = (uint8_t)rnd();
    uint8_t good_sig[64];
    crypto_sign_detached(good_sig, NULL, msg, sizeof msg, sk);
    assert_int_equal(tfm_ed25519_verify(good_pub, good_sig, msg, sizeof msg), TFM_ED25519_VALID);
    uint32_t cases = 0;
    for (int a = 0; a < 5; a++) {
        for (int sign = 0; sign < 2; sign++) {
            hex(k_y[a], pk, 32);
            pk[31] |= (uint8_t)(sign << 7);
            for (int r = 0; r < 5; r++) {
                for (int s0 = 0; s0 < 2; s0++) {
                    uint8_t sig[64] = {0};
                    hex(k_y[r], sig, 32);
                    sig[32] = (uint8_t)s0;
                    assert_int_equal(tfm_ed25519_verify(pk, sig, msg, sizeof msg), TFM_ED25519_INVALID);
                    assert_int_not_equal(crypto_sign_verify_detached(sig, msg, sizeof msg, pk), 0);
                    cases++;
                }
            }
            /* a small-order key with a genuine signature of another key */
            assert_int_equal(tfm_ed25519_verify(pk, good_sig, msg, sizeof msg), TFM_ED25519_INVALID);
            /* a genuine key with a small-order R */
            uint8_t sig[64];
            memcpy(sig, good_sig, 64);
            memcpy(sig, pk, 32);
            assert_int_equal(tfm_ed25519_verify(good_pub, sig, msg, sizeof msg), TFM_ED25519_INVALID);
            assert_int_not_equal(crypto_sign_verify_detached(sig, msg, sizeof msg, good_pub), 0);
        }
    }
    assert_int_equal(cases, 100);
}

/* libsodium's keys and signatures, then one to three random byte changes in the
 * key, R, S or the message: tfm_ed25519_verify and libsodium agree on each. */
static void libsodium_agrees(void **state)
{
    (void)state;
    uint32_t valid = 0, invalid = 0;
    for (int n = 0; n < 40; n++) {
        uint8_t pub[32], sk[64], sig[64], msg[300];
        crypto_sign_keypair(pub, sk);
        const uint32_t len = rnd() % (uint32_t)sizeof msg;
        for (uint32_t i = 0; i < len; i++) msg[i] = (uint8_t)rnd();
        crypto_sign_detached(sig, NULL, msg, len, sk);
        for (int m = 0; m < 50; m++) {
            uint8_t p2[32], s2[64], m2[300];
            memcpy(p2, pub, 32);
            memcpy(s2, sig, 64);
            memcpy(m2, msg, len);
            const uint32_t changes = m == 0 ? 0u : 1u + rnd() % 3u;
            for (uint32_t c = 0; c < changes; c++) {
                const uint32_t where = rnd() % 4u, b = rnd();
                const uint8_t x = (uint8_t)(1u + rnd() % 255u);
                if (where == 0u) p2[b % 32u] ^= x;
                else if (where == 1u) s2[b % 32u] ^= x;
                else if (where == 2u) s2[32u + b % 32u] ^= x;
                else if (len > 0u) m2[b % len] ^= x;
            }
            const int theirs = crypto_sign_verify_detached(s2, m2, len, p2) == 0;
            const int ours = tfm_ed25519_verify(p2, s2, m2, len) == TFM_ED25519_VALID;
            if (ours != theirs) {
                fail_msg("key %d change %d: tfm_ed25519 %d, libsodium %d", n, m, ours, theirs);
            }
            valid += (uint32_t)ours;
            invalid += (uint32_t)!ours;
        }
    }
    print_message("libsodium agrees on %u valid and %u invalid signatures\n", valid, invalid);
    assert_true(valid >= 40u && invalid >= 1900u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sha512_abc),
        cmocka_unit_test(sha512_openssl),
        cmocka_unit_test(rfc8032_vectors),
        cmocka_unit_test(openssl_signatures),
        cmocka_unit_test(small_order_refused),
        cmocka_unit_test(libsodium_agrees),
    };
    if (sodium_init() < 0) {
        return 1;
    }
    return cmocka_run_group_tests(tests, setup, teardown);
}
