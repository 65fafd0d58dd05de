/**
 * @file tfm_can_e2e.h
 * @brief End-to-end protection of tirefm CAN frames, AUTOSAR E2E Profile 1
 *        style (AUTOSAR "Specification of SW-C End-to-End Communication
 *        Protection Library", Profile 1, data id mode "both bytes").
 *
 * CRC: CRC-8 SAE J1850 ("CRC-8/SAE-J1850" in the Williams / reveng
 * catalogue): polynomial 0x1D, initial value 0xFF, no reflection, final XOR
 * 0xFF. Check value: CRC of the ASCII bytes "123456789" = 0x4B.
 *
 * What the CRC covers (every tirefm message, 8 bytes):
 *   crc = CRC8_J1850( data_id & 0xFF, data_id >> 8, frame[1], ..., frame[7] )
 * i.e. the 16-bit data id of the message (DBC attribute TfmE2EDataId, low
 * byte first) followed by every payload byte except the CRC byte itself.
 * The CRC is stored in frame[0] (signal Crc8, bits 0..7); the alive counter
 * is frame[1] bits 0..3 (signal AliveCounter, 0..15, +1 modulo 16 per send).
 * Including the data id means a frame copied to a wrong identifier fails the
 * check even if its payload is intact (masquerading).
 *
 * Constant time: table-driven CRC (one load from a 256-byte const table per
 * byte, fixed iteration count, no data branches; the table index is data, the
 * instruction count is not).
 */
#ifndef TFM_CAN_E2E_H
#define TFM_CAN_E2E_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_CAN_CRC8_POLY   0x1Du
#define TFM_CAN_CRC8_INIT   0xFFu
#define TFM_CAN_CRC8_XOROUT 0xFFu
/** Counter modulus of the 4-bit alive counter. */
#define TFM_CAN_E2E_COUNTER_MOD 16u

/** Continue a CRC-8 register over len bytes (no init, no final XOR). */
uint8_t tfm_can_crc8_update(uint8_t reg, const uint8_t *data, size_t len);
/** One-shot CRC-8 SAE J1850 of a buffer (init 0xFF, final XOR 0xFF). */
uint8_t tfm_can_crc8_j1850(const uint8_t *data, size_t len);

/** The E2E CRC of an 8-byte frame for data_id (frame[0] is not read). */
uint8_t tfm_can_e2e_crc(uint16_t data_id, const uint8_t frame[8]);

/** Write counter (low 4 bits) into frame[1] bits 0..3, then the CRC into
 *  frame[0]. Other bits untouched. */
void tfm_can_e2e_protect(uint8_t frame[8], uint16_t data_id, uint8_t counter);

/** 1 if frame[0] equals the E2E CRC of the frame for data_id, else 0. */
int tfm_can_e2e_crc_ok(uint16_t data_id, const uint8_t frame[8]);

/** The alive counter of a frame: frame[1] & 0x0F. */
uint8_t tfm_can_e2e_counter(const uint8_t frame[8]);

#ifdef __cplusplus
}
#endif

#endif /* TFM_CAN_E2E_H */
