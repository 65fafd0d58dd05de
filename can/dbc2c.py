#!/usr/bin/env python3
"""Generate can/tfm_can_msgs.h and can/tfm_can_msgs.c from can/tirefm.dbc.

Usage: python3 can/dbc2c.py [can/tirefm.dbc [outdir]]

Host tool (not ECU code).  The output is committed; rerun after editing the
DBC and the test tests/can/test_tfm_can_dbc.c (which re-reads the DBC with the
project's own C reader) proves the two still agree.  Shape of the output
follows what cantools' C generator emits (per-message struct of raw integers,
_pack / _unpack / _init as straight-line shifts and masks specialised per
signal, per-signal _encode / _decode / _is_in_range), except that the
physical values are decimal fixed-point integers (see
can/tfm_can_codec.h) because can/ is integer-only ECU code.
"""
import re
import sys
from decimal import Decimal
from pathlib import Path

INT32_MAX = 2**31 - 1


def snake(name):
    s = re.sub(r'(?<=[a-z0-9])(?=[A-Z])', '_', name)
    s = re.sub(r'(?<=[A-Z])(?=[A-Z][a-z])', '_', s)
    return s.lower()


def parse(path):
    text = Path(path).read_text()
    msgs, cur = [], None
    cycle, dataid, optional, comments, choices, msg_comments = {}, {}, {}, {}, {}, {}
    for line in text.splitlines():
        m = re.match(r'^BO_ (\d+) (\w+) *: *(\d+) (\w+)', line)
        if m:
            cur = dict(id=int(m.group(1)), name=m.group(2), length=int(m.group(3)),
                       sender=m.group(4), signals=[])
            msgs.append(cur)
            continue
        m = re.match(r'^ SG_ (\w+) *: *(\d+)\|(\d+)@([01])([+-]) \(([^,]+),([^)]+)\) '
                     r'\[([^|]+)\|([^\]]+)\] "([^"]*)" +(.*)$', line)
        if m:
            cur['signals'].append(dict(
                name=m.group(1), start=int(m.group(2)), size=int(m.group(3)),
                order=int(m.group(4)), signed=m.group(5) == '-',
                factor=Decimal(m.group(6)), offset=Decimal(m.group(7)),
                min=Decimal(m.group(8)), max=Decimal(m.group(9)), unit=m.group(10),
                receivers=m.group(11).strip()))
            continue
        m = re.match(r'^BA_ "GenMsgCycleTime" BO_ (\d+) (\d+);', line)
        if m:
            cycle[int(m.group(1))] = int(m.group(2))
        m = re.match(r'^BA_ "TfmE2EDataId" BO_ (\d+) (\d+);', line)
        if m:
            dataid[int(m.group(1))] = int(m.group(2))
        m = re.match(r'^BA_ "TfmOptional" BO_ (\d+) (\d+);', line)
        if m:
            optional[int(m.group(1))] = int(m.group(2))
        m = re.match(r'^CM_ SG_ (\d+) (\w+) "(.*)";$', line)
        if m:
            comments[(int(m.group(1)), m.group(2))] = m.group(3)
        m = re.match(r'^CM_ BO_ (\d+) "(.*)";$', line)
        if m:
            msg_comments[int(m.group(1))] = m.group(2)
        m = re.match(r'^VAL_ (\d+) (\w+) (.*);', line)
        if m:
            pairs = re.findall(r'(-?\d+) "([^"]*)"', m.group(3))
            choices[(int(m.group(1)), m.group(2))] = [(int(v), l) for v, l in pairs]
    for msg in msgs:
        msg['cycle'] = cycle[msg['id']]
        msg['data_id'] = dataid[msg['id']]
        # TfmOptional (BA_DEF_DEF_ 0): 1 = an input the receiver may never see
        msg['optional'] = optional.get(msg['id'], 0)
        assert msg['optional'] in (0, 1), (msg['name'], 'TfmOptional must be 0 or 1')
        msg['comment'] = msg_comments.get(msg['id'], '')
        for s in msg['signals']:
            s['comment'] = comments[(msg['id'], s['name'])]
            s['choices'] = choices.get((msg['id'], s['name']), [])
    return msgs


def is_int(d):
    return d == d.to_integral_value()


def annotate(msg):
    used = [None] * (8 * msg['length'])
    for s in msg['signals']:
        # bit positions
        pos, bits = s['start'], []
        for _ in range(s['size']):
            bits.append(pos)
            if s['order'] == 1:
                pos += 1
            else:
                pos = pos + 15 if pos % 8 == 0 else pos - 1
        for b in bits:
            assert 0 <= b < len(used), (msg['name'], s['name'], 'outside frame')
            assert used[b] is None, (msg['name'], s['name'], 'overlaps', used[b])
            used[b] = s['name']
        assert 1 <= s['size'] <= 32
        raw_lo = -(1 << (s['size'] - 1)) if s['signed'] else 0
        raw_hi = (1 << (s['size'] - 1)) - 1 if s['signed'] else (1 << s['size']) - 1
        rmin = (s['min'] - s['offset']) / s['factor']
        rmax = (s['max'] - s['offset']) / s['factor']
        assert is_int(rmin) and is_int(rmax), (s['name'], 'min/max not on the raw grid')
        rmin, rmax = int(rmin), int(rmax)
        assert raw_lo <= rmin <= rmax <= raw_hi, (s['name'], 'range exceeds raw width')
        exact = next(k for k in range(0, 10) if all(is_int(v * 10**k) for v in
                     (s['factor'], s['offset'], s['min'], s['max'])))
        k = max(3, exact)
        big = max(abs(s['min']), abs(s['max'])) * 10**k
        if big > INT32_MAX:
            k = exact
        s['exp'] = k
        sc = 10**k
        s['fnum'] = int(s['factor'] * sc)
        s['onum'] = int(s['offset'] * sc)
        s['pmin'] = int(s['min'] * sc)
        s['pmax'] = int(s['max'] * sc)
        s['phys64'] = max(abs(s['pmin']), abs(s['pmax'])) > INT32_MAX
        if s['fnum'] != 1:
            assert max(abs(s['pmin'] - s['onum']), abs(s['pmax'] - s['onum'])) <= INT32_MAX
        assert 0 < s['fnum'] <= INT32_MAX and abs(s['onum']) <= INT32_MAX
        s['rmin'], s['rmax'] = rmin, rmax
        if s['signed']:
            s['ctype'] = next(t for b, t in ((8, 'int8_t'), (16, 'int16_t'), (32, 'int32_t')) if s['size'] <= b)
        else:
            s['ctype'] = next(t for b, t in ((8, 'uint8_t'), (16, 'uint16_t'), (32, 'uint32_t')) if s['size'] <= b)
        s['field'] = snake(s['name'])
        s['role'] = 'TFM_CAN_ROLE_CRC' if s['name'] == 'Crc8' else (
            'TFM_CAN_ROLE_COUNTER' if s['name'] == 'AliveCounter' else 'TFM_CAN_ROLE_DATA')
    msg['snake'] = snake(msg['name'][4:] if msg['name'].startswith('TFM_') else msg['name'])
    msg['upper'] = msg['snake'].upper()
    msg['is_input'] = 1 if msg['sender'] != 'TFM' else 0


def raw_bit_positions(s):
    """DBC bit position (byte * 8 + bit) of raw bit j = 0 (LSB) .. size-1."""
    pos, seq = s['start'], []
    for _ in range(s['size']):
        seq.append(pos)
        if s['order'] == 1:
            pos += 1
        else:
            pos = pos + 15 if pos % 8 == 0 else pos - 1
    # seq runs from the start bit: the LSB for Intel, the MSB for Motorola
    return seq if s['order'] == 1 else seq[::-1]


def segments(s):
    """The signal as byte segments (byte, first bit in the byte, bit count,
    first raw bit): raw bits j0 .. j0+n-1 are bits b0 .. b0+n-1 of byte k.
    Within one byte both byte orders run toward higher bits with j."""
    segs = []
    for j, p in enumerate(raw_bit_positions(s)):
        k, b = p // 8, p % 8
        if segs and segs[-1][0] == k and segs[-1][1] + segs[-1][2] == b and segs[-1][3] + segs[-1][2] == j:
            segs[-1][2] += 1
        else:
            segs.append([k, b, 1, j])
    assert sum(n for _, _, n, _ in segs) == s['size']
    return [tuple(x) for x in segs]


def unpack_expr(s):
    """C expression (uint32_t) of the raw bit pattern of s in src[]."""
    terms = []
    for k, b0, n, j0 in segments(s):
        t = '(uint32_t)src[%d]' % k
        if b0:
            t = '(%s >> %d)' % (t, b0)
        if b0 + n < 8:
            t = '(%s & 0x%Xu)' % (t, (1 << n) - 1)
        if j0:
            t = '(%s << %d)' % (t, j0)
        terms.append(t)
    e = ' | '.join(terms)
    return e if len(terms) == 1 else '(' + e + ')'


def unpack_stmt(s):
    """C statement(s): dst->field = the sign-/zero-extended raw value
    (straight-line, no branch).  Signed: u - 2 * (u & 2^(size-1)) subtracts
    2^size exactly when the sign bit is set; written with named temporaries
    so that only names are cast (MISRA C:2012 rule 10.8)."""
    e = unpack_expr(s)
    if not s['signed']:
        return ['dst->%s = (%s)%s;' % (s['field'], s['ctype'], e)]
    m = 1 << (s['size'] - 1)
    if s['size'] < 32:
        return ['{',
                '    const uint32_t u = %s;' % e,
                '    const uint32_t sign = (u & 0x%Xu) << 1;' % m,
                '    dst->%s = (%s)((int32_t)u - (int32_t)sign);' % (s['field'], s['ctype']),
                '}']
    return ['{',
            '    const uint32_t u = %s;' % e,
            '    const uint32_t top = u >> 31;',
            '    const uint64_t sign = (uint64_t)top << 32;',
            '    dst->%s = (%s)((int64_t)u - (int64_t)sign);' % (s['field'], s['ctype']),
            '}']


def pack_bytes(msg):
    """C expression of every payload byte: the OR of the segments of every
    signal in it (raw values truncated to their width), '0u' if none."""
    per = [[] for _ in range(msg['length'])]
    for s in msg['signals']:
        v = '(uint32_t)src->%s' % s['field']
        for k, b0, n, j0 in segments(s):
            t = v
            if j0:
                t = '(%s >> %d)' % (t, j0)
            if b0 + n < 8:
                t = '(%s & 0x%Xu)' % (t, (1 << n) - 1)
            if b0:
                t = '(%s << %d)' % (t, b0)
            per[k].append(t)
    out = []
    for t in per:
        if not t:
            out.append('0u')
        elif len(t) == 1 and t[0].startswith('('):
            out.append('(uint8_t)' + t[0])
        else:
            out.append('(uint8_t)(%s)' % ' | '.join(t))
    return out


def fmtd(d):
    s = format(d.normalize(), 'f')
    return s


def cstr(s):
    return '"' + s.replace('\\', '\\\\').replace('"', '\\"') + '"'


def phys_unit(s):
    unit = s['unit'] or '(no unit)'
    if s['exp'] == 0:
        return 'units of 1 ' + unit
    return '10^-%d %s' % (s['exp'], unit)


def c_s32(v):
    """An int32 constant as C source (INT32_MIN has no literal)."""
    assert -2**31 <= v < 2**31
    return '(-2147483647 - 1)' if v == -2**31 else '%d' % v


def encode_fn(s, fn, pt, p, si):
    """<sig>_encode: tfm_can_signal_encode's steps with the signal's constants
    (clamp, offset, rounded division, raw clamp), so the compiler folds them
    (a division by a constant is a multiply); the same value for every phys
    (tests/can/test_tfm_can_msgs_all.c compares the two).  Signals with a
    64-bit physical value keep the descriptor call."""
    if s['phys64']:
        return '%s %s_encode(%s phys)\n{\n    return (%s)tfm_can_signal_encode(&%s_signals[%d], (int64_t)phys);\n}\n\n' % (
            s['ctype'], fn, pt, s['ctype'], p, si)
    lo, hi = s['pmin'] - s['onum'], s['pmax'] - s['onum']
    assert -2**31 <= lo and hi < 2**31, (s['name'], 'phys - offset outside int32')
    d = 'p' if s['onum'] == 0 else ('p - %s' % c_s32(s['onum']) if s['onum'] > 0 else 'p + %d' % -s['onum'])
    q = d if s['fnum'] == 1 else 'tfm_can_div_round_s32(%s, %d)' % (d, s['fnum'])
    return ('%s %s_encode(int32_t phys)\n{\n'
            '    /* tfm_can_signal_encode(&%s_signals[%d], phys) with its constants */\n'
            '    const int32_t p = tfm_can_clamp_s32(phys, %s, %s);\n'
            '    const int32_t raw = %s;\n'
            '    return (%s)tfm_can_clamp_s32(raw, %s, %s);\n}\n\n') % (
        s['ctype'], fn, p, si, c_s32(s['pmin']), c_s32(s['pmax']), q, s['ctype'],
        c_s32(s['rmin']), c_s32(s['rmax']))


def range_fn(msg):
    """range_errors_<msg>: the signals whose DBC range is narrower than their
    raw field, compared with it after the generated unpack (both comparisons
    always evaluated, as in tfm_can_message_range_errors)."""
    p = 'tfm_can_' + msg['snake']
    out = ['static uint32_t range_errors_%s(const uint8_t *data)\n{\n' % msg['snake']]
    checks = []
    for sg in msg['signals']:
        lo = -(1 << (sg['size'] - 1)) if sg['signed'] else 0
        hi = (1 << (sg['size'] - 1)) - 1 if sg['signed'] else (1 << sg['size']) - 1
        if sg['rmin'] > lo or sg['rmax'] < hi:
            checks.append(sg)
    if not checks:
        out.append('    (void)data;\n    return 0u;\n}\n\n')
        return ''.join(out)
    out.append('    %s_t m;\n    (void)%s_unpack(&m, data, 8u);\n    uint32_t errors = 0u;\n' % (p, p))
    for sg in checks:
        flo = -(1 << (sg['size'] - 1)) if sg['signed'] else 0
        fhi = (1 << (sg['size'] - 1)) - 1 if sg['signed'] else (1 << sg['size']) - 1
        if sg['ctype'] == 'uint32_t':
            v, lo, hi = 'm.%s' % sg['field'], '%du' % sg['rmin'], '%du' % sg['rmax']
        else:
            v, lo, hi = '(int32_t)m.%s' % sg['field'], c_s32(sg['rmin']), c_s32(sg['rmax'])
        # only the sides where the DBC range is narrower than the field (the
        # other comparison is always false)
        terms = []
        if sg['rmin'] > flo:
            terms.append('((%s < %s) ? 1u : 0u)' % (v, lo))
        if sg['rmax'] < fhi:
            terms.append('((%s > %s) ? 1u : 0u)' % (v, hi))
        out.append('    errors += %s;\n' % ' | '.join(terms))
    out.append('    return errors;\n}\n\n')
    return ''.join(out)


def gen(msgs, dbc_name):
    h, c = [], []
    h.append('''/**
 * @file tfm_can_msgs.h
 * @brief Per-message CAN codec of %s (GENERATED by can/dbc2c.py - do not edit).
 *
 * For every message: a struct of raw signal values (smallest stdint type,
 * each commented with raw range, DBC scale, offset, physical range and unit),
 * TFM_CAN_<MSG>_FRAME_ID / _LENGTH / _CYCLE_TIME_MS / _DATA_ID / _OPTIONAL
 * (DBC attribute TfmOptional: 1 = an input the sender may never transmit,
 * see can/tfm_can_rx.h), and
 *   int  tfm_can_<msg>_pack(uint8_t *dst, const tfm_can_<msg>_t *src, size_t size)
 *        -> bytes written (8) or TFM_CAN_ERR_ARG / TFM_CAN_ERR_SIZE (size < 8);
 *        each raw value is truncated to its bit width; dst[0..7] fully written.
 *   int  tfm_can_<msg>_unpack(tfm_can_<msg>_t *dst, const uint8_t *src, size_t size)
 *        -> TFM_CAN_OK or an error (size < 8); bytes past 8 are ignored.
 *   int  tfm_can_<msg>_init(tfm_can_<msg>_t *msg) -> all raw values 0.
 *   TFM_CAN_<MSG>_SIGNALS(X)  X-macro: X(field, type) for every signal;
 *   TFM_CAN_MESSAGE_LIST(X)   X-macro: X(msg, MSG) for every message.
 * pack / unpack are straight-line code specialised per signal at generation
 * time (shifts and masks of the bytes each signal covers, sign extension by
 * mask; constant time), bit-identical to tfm_can_signal_put / _get of the
 * descriptors (tests/can/test_tfm_can_codec_ref.c).
 * For every signal:
 *   <raw type>  tfm_can_<msg>_<sig>_encode(<phys type> phys)  (clamped to the
 *               DBC range, rounded to nearest, ties away from zero)
 *   <phys type> tfm_can_<msg>_<sig>_decode(<raw type> raw)    (exact)
 *   int         tfm_can_<msg>_<sig>_is_in_range(<raw type> raw)
 * The physical value is a decimal fixed-point integer: DBC physical value
 * x 10^e, e stated per signal below (see tfm_can_codec.h).
 *
 * End-to-end protection (every message): byte 0 is Crc8, byte 1 bits 0..3
 * AliveCounter; see tfm_can_e2e.h for what the CRC covers.
 */
#ifndef TFM_CAN_MSGS_H
#define TFM_CAN_MSGS_H

#include <stddef.h>
#include <stdint.h>

#include "tfm_can_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_CAN_MESSAGE_COUNT %du
/** Descriptor table of every message, in DBC order. */
extern const tfm_can_message_t tfm_can_messages[TFM_CAN_MESSAGE_COUNT];
/** tfm_can_message_range_errors(msg, data) with the message's constants for
 *  the received messages' descriptors in tfm_can_messages (unpack, then each signal whose DBC
 *  range is narrower than its raw field compared with it); any other
 *  descriptor takes the descriptor loop.  The same count for every payload
 *  (tests/can/test_tfm_can_msgs_all.c compares the two). */
uint32_t tfm_can_msgs_range_errors(const tfm_can_message_t *msg, const uint8_t *data);
''' % (dbc_name, len(msgs)))
    c.append('''/* GENERATED by can/dbc2c.py from %s - do not edit. */
#include "tfm_can_msgs.h"

#include <string.h>

''' % dbc_name)
    for mi, msg in enumerate(msgs):
        p = 'tfm_can_' + msg['snake']
        U = 'TFM_CAN_' + msg['upper']
        h.append('\n/* ---- %s (0x%03X), %s -> %s, every %d ms ---- */\n' % (
            msg['name'], msg['id'], msg['sender'], msg['signals'][0]['receivers'], msg['cycle']))
        h.append('/* %s */\n' % msg['comment'])
        h.append('#define %s_FRAME_ID 0x%03Xu\n#define %s_LENGTH %du\n#define %s_CYCLE_TIME_MS %du\n'
                 '#define %s_DATA_ID 0x%04Xu\n#define %s_OPTIONAL %du\n#define %s_INDEX %du\n' % (
                     U, msg['id'], U, msg['length'], U, msg['cycle'], U, msg['data_id'], U, msg['optional'],
                     U, mi))
        for s in msg['signals']:
            for v, l in s['choices']:
                h.append('#define %s_%s_%s_CHOICE %du\n' % (U, s['field'].upper(), snake(l).upper(), v))
        h.append('typedef struct {\n')
        for s in msg['signals']:
            h.append('    /** %s. Raw %d..%d, scale %s, offset %s, physical %s..%s %s; '
                     'bits %d|%d %s %s. */\n    %s %s;\n' % (
                         s['comment'].rstrip('.').replace('*/', '* /'), s['rmin'], s['rmax'], fmtd(s['factor']),
                         fmtd(s['offset']), fmtd(s['min']), fmtd(s['max']), s['unit'] or '(no unit)',
                         s['start'], s['size'], 'Motorola' if s['order'] == 0 else 'Intel',
                         'signed' if s['signed'] else 'unsigned', s['ctype'], s['field']))
        h.append('} %s_t;\n' % p)
        h.append('/** X-macro of the fields of %s_t: X(field, type) per signal, DBC order. */\n' % p)
        h.append('#define %s_SIGNALS(X) %s\n' % (U, ' '.join('X(%s, %s)' % (s['field'], s['ctype'])
                                                            for s in msg['signals'])))
        h.append('extern const tfm_can_signal_t %s_signals[%du];\n' % (p, len(msg['signals'])))
        h.append('int %s_pack(uint8_t *dst, const %s_t *src, size_t size);\n' % (p, p))
        h.append('int %s_unpack(%s_t *dst, const uint8_t *src, size_t size);\n' % (p, p))
        h.append('int %s_init(%s_t *msg);\n' % (p, p))
        for s in msg['signals']:
            pt = 'int64_t' if s['phys64'] else 'int32_t'
            fn = '%s_%s' % (p, s['field'])
            h.append('/** %s: physical in %s, %d..%d. */\n' % (s['name'], phys_unit(s), s['pmin'], s['pmax']))
            h.append('%s %s_encode(%s phys);\n%s %s_decode(%s raw);\nint %s_is_in_range(%s raw);\n' % (
                s['ctype'], fn, pt, pt, fn, s['ctype'], fn, s['ctype']))
        # ---- C
        for si, s in enumerate(msg['signals']):
            if s['choices']:
                c.append('static const tfm_can_choice_t %s_%s_choices[%d] = {\n' % (p, s['field'], len(s['choices'])))
                for v, l in s['choices']:
                    c.append('    { %d, %s },\n' % (v, cstr(l)))
                c.append('};\n')
        c.append('const tfm_can_signal_t %s_signals[%du] = {\n' % (p, len(msg['signals'])))
        for s in msg['signals']:
            ch = '%s_%s_choices' % (p, s['field']) if s['choices'] else 'NULL'
            c.append('    { %s, %du, %du, %s, %du, %s, %du, %du, 0u, %d, %d, INT64_C(%d), INT64_C(%d), '
                     'INT64_C(%d), INT64_C(%d), %s, %s },\n' % (
                         cstr(s['name']), s['start'], s['size'],
                         'TFM_CAN_MOTOROLA' if s['order'] == 0 else 'TFM_CAN_INTEL',
                         1 if s['signed'] else 0, s['role'], s['exp'], len(s['choices']),
                         s['fnum'], s['onum'], s['pmin'], s['pmax'], s['rmin'], s['rmax'],
                         cstr(s['unit']), ch))
        c.append('};\n\n')
        c.append('int %s_pack(uint8_t *dst, const %s_t *src, size_t size)\n{\n' % (p, p))
        c.append('    if ((dst == NULL) || (src == NULL)) {\n        return TFM_CAN_ERR_ARG;\n    }\n')
        c.append('    if (size < %du) {\n        return TFM_CAN_ERR_SIZE;\n    }\n' % msg['length'])
        assert msg['length'] == 8, (msg['name'], 'straight-line pack/unpack expect 8 bytes')
        c.append('    /* straight-line, per byte: the bits of every signal in it */\n')
        for k, e in enumerate(pack_bytes(msg)):
            c.append('    dst[%d] = %s;\n' % (k, e))
        c.append('    return (int)%du;\n}\n\n' % msg['length'])
        c.append('int %s_unpack(%s_t *dst, const uint8_t *src, size_t size)\n{\n' % (p, p))
        c.append('    if ((dst == NULL) || (src == NULL)) {\n        return TFM_CAN_ERR_ARG;\n    }\n')
        c.append('    if (size < %du) {\n        return TFM_CAN_ERR_SIZE;\n    }\n' % msg['length'])
        c.append('    /* straight-line, per signal: its byte segments, sign extension by mask */\n')
        for si, s in enumerate(msg['signals']):
            for line in unpack_stmt(s):
                c.append('    %s\n' % line)
        c.append('    return TFM_CAN_OK;\n}\n\n')
        c.append('int %s_init(%s_t *msg)\n{\n    if (msg == NULL) {\n        return TFM_CAN_ERR_ARG;\n    }\n'
                 '    (void)memset(msg, 0, sizeof(*msg));\n    return TFM_CAN_OK;\n}\n\n' % (p, p))
        for si, s in enumerate(msg['signals']):
            pt = 'int64_t' if s['phys64'] else 'int32_t'
            fn = '%s_%s' % (p, s['field'])
            c.append(encode_fn(s, fn, pt, p, si))
            c.append('%s %s_decode(%s raw)\n{\n    return (%s)tfm_can_signal_decode(&%s_signals[%d], (int64_t)raw);\n}\n\n' % (
                pt, fn, s['ctype'], pt, p, si))
            c.append('int %s_is_in_range(%s raw)\n{\n    return tfm_can_signal_in_range(&%s_signals[%d], (int64_t)raw);\n}\n\n' % (
                fn, s['ctype'], p, si))
    # only the messages the module receives: their range check runs on the
    # receive supervision's path; the others keep the descriptor loop
    for msg in msgs:
        if msg['is_input']:
            c.append(range_fn(msg))
    c.append('const tfm_can_message_t tfm_can_messages[TFM_CAN_MESSAGE_COUNT] = {\n')
    for msg in msgs:
        p = 'tfm_can_' + msg['snake']
        names = [s['name'] for s in msg['signals']]
        crc = names.index('Crc8') if 'Crc8' in names else -1
        cnt = names.index('AliveCounter') if 'AliveCounter' in names else -1
        c.append('    { %s, 0x%03Xu, %du, 0u, %du, 0x%04Xu, %du, %d, %d, %du, %s, %s_signals },\n' % (
            cstr(msg['name']), msg['id'], msg['length'], msg['cycle'], msg['data_id'],
            len(msg['signals']), crc, cnt, msg['is_input'], cstr(msg['sender']), p))
    c.append('};\n')
    c.append('\nuint32_t tfm_can_msgs_range_errors(const tfm_can_message_t *msg, const uint8_t *data)\n{\n')
    c.append('    if ((msg == NULL) || (data == NULL)) {\n        return 1u;\n    }\n')
    c.append('    /* which descriptor is fixed per receive slot, never by the data */\n')
    for k, msg in enumerate(msgs):
        if msg['is_input']:
            c.append('    if (msg == &tfm_can_messages[%d]) {\n        return range_errors_%s(data);\n    }\n' % (k, msg['snake']))
    c.append('    return tfm_can_message_range_errors(msg, data);\n}\n')
    h.append('\n/** X-macro of every message, DBC order: X(msg, MSG) with tfm_can_<msg>_t and\n'
             ' *  TFM_CAN_<MSG>_... (e.g. for tests: X(msg, MSG) -> TFM_CAN_<MSG>_SIGNALS(...)). */\n')
    h.append('#define TFM_CAN_MESSAGE_LIST(X) %s\n' % ' '.join('X(%s, %s)' % (m['snake'], m['upper']) for m in msgs))
    h.append('\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* TFM_CAN_MSGS_H */\n')
    return ''.join(h), ''.join(c)


def main():
    dbc = sys.argv[1] if len(sys.argv) > 1 else 'can/tirefm.dbc'
    out = Path(sys.argv[2] if len(sys.argv) > 2 else 'can')
    msgs = parse(dbc)
    for m in msgs:
        annotate(m)
    h, c = gen(msgs, Path(dbc).name)
    (out / 'tfm_can_msgs.h').write_text(h)
    (out / 'tfm_can_msgs.c').write_text(c)


if __name__ == '__main__':
    main()
