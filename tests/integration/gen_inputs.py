#!/usr/bin/env python3
"""Deterministic ESC -> TFM input traffic for the integration tests.

    tests/integration/gen_inputs.py DBC OUT_DIR

Writes (committed copies live in tests/integration/data/):
  drive.log    candump log (interface vcan0, time from 0) of the seven input
               messages of can/tirefm.dbc, every 10 ms each, message i at
               offset i ms, 5.0 s:
                 0.0-1.0 s  cruise 25 m/s, straight
                 1.0-3.0 s  braking 6 m/s^2, ABS-like front slip cycling
                            -3 %..-13 % (120 ms), rear -2 %..-7 % (90 ms),
                            400 N load transfer, gentle steering
                 2.0 s      road friction estimate 1.00 -> 0.50
                 1.5-2.5 s  split-mu in TFM_RoadMuWheels: right wheels at
                            0.4 x the left (MuRoad stays the left value)
                 3.0-3.6 s  every input stops (600 ms: timeout -> SafeState;
                            long enough to exceed 3 periods even when a slow
                            emulated guest skips most 1 ms deadlines)
                 3.6-5.0 s  inputs resume (counters continue), 13 m/s, turning
  inject.log   candump log for canplayer, TFM_RoadTire 8 ms apart (more than
               half a period: faster is refused as too fast, REJECT_RATE): counter 0
               (sync), 1 (accepted), 1 again (repeated counter), 7 (counter
               jump), 8 with a wrong CRC-8. Played with canplayer because the
               counter checks need the frames within the 30 ms timeout (after
               it the supervisor rightly drops the counter reference), and one
               cansend process start in the emulated guest takes ~60 ms.
  filter.log   the first second of drive.log with 3 remote and 3 CAN FD frames
               on input ids between the inputs (the receive filter drops them)
  cansend.txt  frames for cansend (one ID#DATA per line), sent >= 1 s after
               inject.log (the slot has timed out: no counter reference):
               TFM_RoadTire counter 0 (sync, not committed), 0 again
               (repeated counter), 7 (counter jump), 8 with a wrong CRC-8, and
               a 2-byte frame (DLC error). Nothing is committed, so the
               latched timeout never drops the reference between these
               frames, however slowly cansend starts: the results do not
               depend on timing.
  Expected in TFM_HealthFaults: CrcErrors 2, CounterErrors 4, DlcErrors 1.

Signals are packed from the DBC's own definitions (start bit, length, byte
order, sign, factor, offset), the E2E CRC-8 SAE J1850 over the data id (low,
high) and bytes 1..7 (can/tfm_can_e2e.h). Standard library only.
"""
import math
import os
import re
import sys


def parse_dbc(path):
    msgs = {}
    data_ids = {}
    cur = None
    sg = re.compile(r'\s*SG_ (\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)')
    for line in open(path, encoding='utf-8'):
        m = re.match(r'BO_ (\d+) (\w+):\s*(\d+)', line)
        if m:
            cur = {'id': int(m.group(1)), 'name': m.group(2), 'len': int(m.group(3)), 'signals': {}}
            msgs[cur['name']] = cur
            continue
        m = sg.match(line)
        if m and cur is not None:
            cur['signals'][m.group(1)] = {
                'start': int(m.group(2)), 'size': int(m.group(3)),
                'intel': m.group(4) == '1', 'signed': m.group(5) == '-',
                'factor': float(m.group(6)), 'offset': float(m.group(7))}
            continue
        if not line.strip():
            cur = None
        m = re.match(r'BA_ "TfmE2EDataId" BO_ (\d+) (\d+);', line)
        if m:
            data_ids[int(m.group(1))] = int(m.group(2))
    for msg in msgs.values():
        msg['data_id'] = data_ids.get(msg['id'], 0)
    return msgs


def bit_positions(sig):
    """Frame bit numbers of the signal, from its LSB to its MSB."""
    if sig['intel']:
        return [sig['start'] + i for i in range(sig['size'])]
    pos, out = sig['start'], []
    for _ in range(sig['size']):  # Motorola: start = MSB, sawtooth order
        out.append(pos)
        pos = pos + 15 if pos % 8 == 0 else pos - 1
    return list(reversed(out))


def pack(msg, values):
    data = [0] * msg['len']
    for name, phys in values.items():
        sig = msg['signals'][name]
        raw = int(math.floor((phys - sig['offset']) / sig['factor'] + 0.5))
        raw &= (1 << sig['size']) - 1
        for i, b in enumerate(bit_positions(sig)):
            if (raw >> i) & 1:
                data[b // 8] |= 1 << (b % 8)
    return data


def crc8_e2e_p11(data):
    """CRC-8 SAE J1850 (poly 0x1D) as AUTOSAR E2E Profile 11 uses it: start
    value 0x00, no final XOR (can/tfm_can_e2e.h)."""
    crc = 0x00
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def protect(msg, data, counter):
    """E2E_P11Protect, DataIDMode BOTH: counter 0..14 in byte 1 bits 0..3,
    CRC over data id low, high, bytes 1..7 in byte 0."""
    data[1] = (data[1] & 0xF0) | (counter % 15)
    data[0] = crc8_e2e_p11([msg['data_id'] & 0xFF, msg['data_id'] >> 8] + data[1:8])
    return data


def tri(t, period, amp):
    p = t % period
    half = period / 2.0
    return amp * (p if p < half else period - p) / half


ORDER = ['TFM_WheelSpeedFront', 'TFM_WheelSpeedRear', 'TFM_VehicleMotion', 'TFM_Accel',
         'TFM_WheelLoads', 'TFM_RoadTire', 'TFM_RoadMuWheels']
RADIUS = 0.306


def state(t):
    """Physical values at time t (s)."""
    if t < 1.0:
        vx, kf, kr, ax, transfer = 25.0, 0.0, 0.0, 0.0, 0.0
    elif t < 3.0:
        tb = t - 1.0
        vx = 25.0 - 6.0 * tb
        kf = -0.03 - tri(tb, 0.120, 0.10)
        kr = -0.02 - tri(tb, 0.090, 0.05)
        ax, transfer = -6.0, 400.0
    else:
        # steady: a constant speed, so no longitudinal acceleration (the ECU
        # moves VehicleSpeed with LongAccel to each axle's wheel-speed time)
        vx, kf, kr, ax, transfer = 13.0, -0.02, -0.01, 0.0, 100.0
    steer = tri(t, 0.8, 0.02) - 0.01 if t < 3.6 else 0.04
    yaw = vx * steer / 2.7
    mu = 1.0 if t < 2.0 else 0.5
    mu_right = 0.4 * mu if 1.5 <= t < 2.5 else mu
    om_f = vx * (1.0 + kf) / RADIUS
    om_r = vx * (1.0 + kr) / RADIUS
    return {
        'TFM_WheelSpeedFront': {'QualFL': 3, 'QualFR': 3, 'OmegaFL': om_f + 0.03, 'OmegaFR': om_f - 0.03},
        'TFM_WheelSpeedRear': {'QualRL': 3, 'QualRR': 3, 'OmegaRL': om_r, 'OmegaRR': om_r},
        'TFM_VehicleMotion': {'QualMotion': 3, 'QualSteer': 3, 'VehicleSpeed': vx, 'YawRate': yaw,
                              'SteerAngle': steer},
        'TFM_Accel': {'QualAx': 3, 'QualAy': 3, 'QualVy': 3, 'LongAccel': ax, 'LatAccel': vx * yaw,
                      'LatSpeed': -0.5 * steer},
        'TFM_WheelLoads': {'QualLoad': 3, 'LoadSource': 2, 'FzFL': 4000 + transfer + 1000 * steer,
                           'FzFR': 4000 + transfer - 1000 * steer, 'FzRL': 3200 - transfer,
                           'FzRR': 3200 - transfer},
        'TFM_RoadTire': {'QualMu': 3, 'QualPressure': 3, 'MuRoad': mu, 'PressureFL': 230,
                         'PressureFR': 230, 'PressureRL': 220, 'PressureRR': 220},
        'TFM_RoadMuWheels': {'QualMuFL': 3, 'QualMuFR': 3, 'QualMuRL': 3, 'QualMuRR': 3,
                             'MuFL': mu, 'MuFR': mu_right, 'MuRL': mu, 'MuRR': mu_right},
    }


def frame_text(msg, data):
    return '%03X#%s' % (msg['id'], ''.join('%02X' % b for b in data))


def main():
    if len(sys.argv) != 3:
        sys.exit('usage: gen_inputs.py DBC OUT_DIR')
    msgs = parse_dbc(sys.argv[1])
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    counters = {name: 0 for name in ORDER}
    lines = []
    for ms in range(5000):
        i = ms % 10
        if i >= len(ORDER):
            continue
        if 3000 <= ms < 3600:
            continue  # every input stops
        name = ORDER[i]
        msg = msgs[name]
        t = ms / 1000.0
        data = protect(msg, pack(msg, state(t)[name]), counters[name])
        counters[name] = (counters[name] + 1) % 15
        lines.append('(%d.%06d) vcan0 %s' % (ms // 1000, (ms % 1000) * 1000, frame_text(msg, data)))
    with open(os.path.join(out, 'drive.log'), 'w') as fp:
        fp.write('\n'.join(lines) + '\n')
    # filter.log: the first second of drive.log with remote and CAN FD frames
    # on supervised ids between the inputs (s6 filter: the live ECU's kernel
    # filter and classic socket drop them; tirefm_replay drops them alike)
    extra = [(200500, '0C0#R'), (300500, '0A0#R8'), (400500, '0C1##1' + '00' * 8),
             (500500, '0B0##0' + '11' * 12), (600500, '0C0##5' + '22' * 8), (700500, '0A1#R')]
    first = [(int(l[1:l.index('.')]) * 1000000 + int(l[l.index('.') + 1:l.index(')')]), l) for l in lines]
    first = [x for x in first if x[0] < 1000000]
    for us, f in extra:
        first.append((us, '(%d.%06d) vcan0 %s' % (us // 1000000, us % 1000000, f)))
    first.sort(key=lambda x: x[0])
    with open(os.path.join(out, 'filter.log'), 'w') as fp:
        fp.write('\n'.join(l for _, l in first) + '\n')
    road = msgs['TFM_RoadTire']
    vals = state(0.0)['TFM_RoadTire']
    inject = []
    for c in (0, 1, 1, 7):
        inject.append(frame_text(road, protect(road, pack(road, vals), c)))
    bad = protect(road, pack(road, vals), 8)
    bad[0] ^= 0x5A
    inject.append(frame_text(road, bad))
    with open(os.path.join(out, 'inject.log'), 'w') as fp:
        for k, f in enumerate(inject):
            fp.write('(0.%06d) vcan0 %s\n' % (8000 * k, f))
    cansend = [frame_text(road, protect(road, pack(road, vals), c)) for c in (0, 0, 7)]
    bad = protect(road, pack(road, vals), 8)
    bad[0] ^= 0xA5
    cansend += [frame_text(road, bad), '%03X#1122' % road['id']]
    with open(os.path.join(out, 'cansend.txt'), 'w') as fp:
        fp.write('\n'.join(cansend) + '\n')
    print('gen_inputs: %d frames in drive.log, %d in inject.log, %d in cansend.txt'
          % (len(lines), len(inject), len(cansend)))


if __name__ == '__main__':
    main()
