#!/usr/bin/python3
"""Host checks of the XCP session in the VM (tests/vm/xcp.sh; master tests/vm/xcp_master.py).

    check_xcp.py --out DIR --a2l A2L --decode tirefm_decode --eval tirefm_eval --blob-c firmware/tfm_default_calibration.c

DIR holds the guest's master.json, tx.log (frames the ECU sent, stamped cycle x 1 ms),
rx.log (frames it received, stamped with their cycle), bus.log (candump -L of vcan0,
kernel time stamps). Checks, one PASS / FAIL line each:
  session     no answer before CONNECT; CONNECT / GET_ID facts
  polled      every MEASUREMENT of the A2L answered at its address; outputs, health
              and inputs equal to the decoded frames of the steady phase (within half
              the DBC step of the frame's signal)
  errors      the XCP error codes of the bad commands; a wrong key stays locked
  daq         the 1 ms list on every cycle and the 10 ms list on every 10th (slave
              time stamps exact; bus time stamps: mean period within 20 %); each 10 ms
              sample equal to the output frames the ECU sent in that cycle
  calibrate   the working page read back; the switch answered; the ECU runs exactly
              the downloaded blob (TableCrc = CRC-32 of the blob with the changed
              table); outputs on the working page and back on the reference page as
              tirefm_eval predicts for the two blobs on the ECU's own inputs; the
              output frames on the bus change at the switch and back
"""
import argparse
import json
import math
import re
import struct
import subprocess
import sys
import zlib

WHEELS = ['FL', 'FR', 'RL', 'RR']
FAILS = []


def check(ok, what, detail=''):
    print('%s xcp: %s%s' % ('PASS' if ok else 'FAIL', what, (': ' + detail) if detail else ''))
    if not ok:
        FAILS.append(what)


def decode(tool, log):
    out = subprocess.run([tool, log], capture_output=True, text=True, check=False).stdout
    frames = []
    for line in out.splitlines():
        j = json.loads(line)
        if 'signals' in j:
            j['cycle'] = int(round(j['t'] * 1000))
            frames.append(j)
    return frames


def q(raw, n):
    return raw / float(1 << n)


# output measurement -> (message of the wheel, signal, frac bits, half step, transform)
OUT_MAP = [('fx_q12', 'TFM_Forces', 'Fx', 12, 1.0), ('fy_q12', 'TFM_Forces', 'Fy', 12, 1.0),
           ('mz_q12', 'TFM_Forces', 'Mz', 12, 0.25), ('utilization_q16', 'TFM_Forces', 'Utilization', 16, 0.0025),
           ('fx_max_brake_q12', 'TFM_Limits', 'FxMaxBrake', 12, 2.5), ('fy_max_q12', 'TFM_Limits', 'FyMax', 12, 2.5),
           ('slip_ratio_peak_brake_q16', 'TFM_Limits', 'SlipPeakBrake', 16, 0.001),
           ('slip_ratio_peak_drive_q16', 'TFM_Limits', 'SlipPeakDrive', 16, 0.001),
           ('slip_angle_peak_q16', 'TFM_Limits', 'AlphaPeak', 16, 0.0005)]


def close(meas_phys, frame_phys, half, sig):
    if sig == 'SlipPeakBrake':
        meas_phys = abs(meas_phys)
    # half the DBC step, plus half the 10^-3 quantum of the codec's physical value
    # (the firmware converts Q -> 10^-3 units -> DBC raw: two roundings)
    return abs(meas_phys - frame_phys) <= half + 0.0005 + 1e-6


def blob_bytes(path):
    text = open(path).read().split('= {', 1)[1].split('};', 1)[0]  # the blob array (the trailer array follows)
    return bytearray(int(h, 16) for h in re.findall(r'0x([0-9A-F]{2})', text))


def table_info(blob, tid):
    tabdir, ntab = struct.unpack_from('<I', blob, 20)[0], struct.unpack_from('<H', blob, 14)[0]
    for i in range(ntab):
        t = struct.unpack_from('<HBBBBBBBBHII', blob, tabdir + 20 * i)
        if t[0] == tid:
            return t[10], t[11]
    raise KeyError(tid)


def eval_outputs(tool, blob_path, vals):
    """tirefm_eval on the ECU's own inputs (vehicle motion -> wheel-frame velocity as the core does)."""
    x = [1.2, 1.2, -1.5, -1.5]
    y = [0.8, -0.8, 0.8, -0.8]
    vx, vy, yaw = q(vals['in.vehicle_vx_q16'], 16), q(vals['in.vehicle_vy_q16'], 16), q(vals['in.yaw_rate_q16'], 16)
    lines = ['wheel,omega_rad_s,vx_m_s,vy_m_s,fz_n,camber_rad,pressure_kpa,mu_road']
    for w, W in enumerate(WHEELS):
        d = q(vals['in.%s.steer_q16' % W], 16)
        # the vehicle speed at the time of this axle's wheel speeds (axle_dvx_q16)
        dvx = q(vals['in.%s.axle_dvx_q16' % ('front' if w < 2 else 'rear')], 16)
        vxv, vyv = vx + dvx - yaw * y[w], vy + yaw * x[w]
        lines.append('%d,%.6f,%.6f,%.6f,%.3f,%.6f,%.4f,%.6f' % (
            w, q(vals['in.%s.omega_q16' % W], 16), vxv * math.cos(d) + vyv * math.sin(d),
            vyv * math.cos(d) - vxv * math.sin(d), q(vals['in.%s.fz_q12' % W], 12), q(vals['in.%s.camber_q16' % W], 16),
            q(vals['in.%s.pressure_q16' % W], 16), q(vals['in.%s.mu_road_q16' % W], 16)))
    r = subprocess.run([tool, '--tables', blob_path], input='\n'.join(lines) + '\n', capture_output=True, text=True)
    rows = [l.split(',') for l in r.stdout.strip().splitlines()]
    head = rows[0]
    return [dict(zip(head, map(float, row))) for row in rows[1:]]


def main():
    ap = argparse.ArgumentParser()
    for k in ('out', 'a2l', 'decode', 'eval', 'blob_c'):
        ap.add_argument('--' + k.replace('_', '-'), dest=k, required=True)
    a = ap.parse_args()
    try:
        R = json.load(open(a.out + '/master.json'))
    except (OSError, ValueError) as e:
        check(False, 'master results', str(e))
        return 1
    tx = decode(a.decode, a.out + '/tx.log')
    rx = decode(a.decode, a.out + '/rx.log')
    # ---- session
    check(R['silent_before_connect'], 'no answer to GET_STATUS before CONNECT')
    c = R['connect']
    check(c[0] == 0xFF and c[1] == 0x05 and c[3] == 8 and c[4] == 8, 'CONNECT: CAL/PAG + DAQ, MAX_CTO 8, MAX_DTO 8',
          ' '.join('%02X' % b for b in c))
    check(R['status'][2] == 0x05, 'GET_STATUS after CONNECT: CAL/PAG and DAQ locked')
    check(R['a2l_name'] == 'tirefm_ecu', 'GET_ID 1 (by UPLOAD) names the A2L', R['a2l_name'])
    # ---- polled measurement vs the steady frames
    polled = R['polled']
    bad = [k for k, v in polled.items() if 'raw' not in v]
    check(not bad and len(polled) == R['a2l_measurements'] > 100,
          'every MEASUREMENT of the A2L read at its address (%d)' % len(polled), ', '.join(bad[:5]))
    k0 = R['polled_clock']
    steady = [f for f in tx if k0 - 3000 < f['cycle'] <= k0 and f['cycle'] >= 500]
    nchk, mism = 0, []
    for w, W in enumerate(WHEELS):
        for field, msg, sig, frac, half in OUT_MAP:
            fr = [f for f in steady if f['name'] == msg + W]
            if not fr:
                mism.append('no %s%s frames' % (msg, W))
                continue
            vals = {f['signals'][sig] for f in fr}
            v = q(polled['out.%s.%s' % (W, field)]['raw'], frac)
            if len(vals) != 1 or not close(v, fr[-1]['signals'][sig], half, sig):
                mism.append('%s.%s %.4f vs %s' % (W, field, v, sorted(vals)[:3]))
            nchk += 1
        fr = [f for f in steady if f['name'] == 'TFM_DriveLimits']
        v = q(polled['out.%s.fx_max_drive_q12' % W]['raw'], 12)
        if not fr or not close(v, fr[-1]['signals']['FxMaxDrive' + W], 2.5, ''):
            mism.append('%s.fx_max_drive' % W)
        nchk += 1
    h = [f for f in tx if f['name'] == 'TFM_HealthCalib' and f['cycle'] <= k0]
    if not h or polled['health.table_crc']['raw'] != h[-1]['signals']['TableCrc'] or \
            polled['health.table_id']['raw'] != h[-1]['signals']['TableId']:
        mism.append('health.table_crc / table_id')
    hs = [f for f in tx if f['name'] == 'TFM_Health' and f['cycle'] <= k0]
    if not hs or polled['health.state']['raw'] != hs[-1]['signals']['State']:
        mism.append('health.state')
    nchk += 3
    # inputs: the steady frames the ECU received
    rxs = [f for f in rx if f['cycle'] <= k0]
    last = {f['name']: f['signals'] for f in rxs}
    IN = [('omega_q16', 'TFM_WheelSpeed%s' % ('Front' if W in ('FL', 'FR') else 'Rear'), 'Omega' + W, 16, 0.005)
          for W in WHEELS]
    for w, W in enumerate(WHEELS):
        for field, msg, sig, frac, tol in [IN[w], ('fz_q12', 'TFM_WheelLoads', 'Fz' + W, 12, 0.01),
                                           ('pressure_q16', 'TFM_RoadTire', 'Pressure' + W, 16, 0.01),
                                           ('mu_road_q16', 'TFM_RoadMuWheels', 'Mu' + W, 16, 0.0001)]:
            v = q(polled['in.%s.%s' % (W, field)]['raw'], frac)
            if msg not in last or abs(v - last[msg][sig]) > tol:
                mism.append('in.%s.%s %.4f vs %s' % (W, field, v, last.get(msg, {}).get(sig)))
            nchk += 1
    for field, msg, sig, tol in [('vehicle_vx_q16', 'TFM_VehicleMotion', 'VehicleSpeed', 0.005),
                                 ('yaw_rate_q16', 'TFM_VehicleMotion', 'YawRate', 0.0001),
                                 ('vehicle_vy_q16', 'TFM_Accel', 'LatSpeed', 0.0005)]:
        v = q(polled['in.' + field]['raw'], 16)
        if msg not in last or abs(v - last[msg][sig]) > tol:
            mism.append('in.%s %.5f vs %s' % (field, v, last.get(msg, {}).get(sig)))
        nchk += 1
    check(not mism, 'polled measurements equal the decoded frames of the steady phase (%d compared)' % nchk,
          '; '.join(mism[:6]))
    # ---- bad commands
    e = R['errors']
    want = {'unknown': 0x20, 'short_upload_syntax': 0x21, 'outside_segments': 0x24, 'upload_8_bytes': 0x22,
            'download_locked': 0x25, 'set_cal_page_locked': 0x25, 'daq_locked': 0x25, 'wrong_key': 0x25,
            'download_still_locked': 0x25}
    got = {k: e.get(k) for k in want}
    check(got == want, 'error packets: ERR_CMD_UNKNOWN, _CMD_SYNTAX, _ACCESS_DENIED, _OUT_OF_RANGE, _ACCESS_LOCKED',
          ', '.join('%s=%s' % (k, v) for k, v in got.items() if v != want[k]))
    check(e['after_wrong_key_silent'] and e['after_wrong_key_protection'] == 0x05,
          'a wrong key disconnects and the resources stay locked after a new CONNECT')
    # ---- DAQ
    d = R['daq']
    dt = [(t, bytes.fromhex(h)) for t, h in d['dtos']]
    l0 = [b for _, b in dt if b[0] == d['first_pid'][0]]
    l1first = d['first_pid'][1]
    l1 = [b for _, b in dt if b[0] == l1first]
    ts0 = [struct.unpack_from('<I', b, 1)[0] for b in l0]
    ts1 = [struct.unpack_from('<I', b, 1)[0] for b in l1]
    cyc_ok = all(struct.unpack('<I', b[5:8] + b'\0')[0] == ((t + 1) & 0xFFFFFF) for b, t in zip(l0, ts0))
    check(len(ts0) > 500 and all(b - a == 1 for a, b in zip(ts0, ts0[1:])) and cyc_ok,
          'DAQ list 0 (event 1 ms): a packet every cycle, time stamp = cycle, sampled after the step',
          '%d packets, cycles %s..%s' % (len(ts0), ts0[:1], ts0[-1:]))
    check(len(ts1) > 50 and all(t % 10 == 0 for t in ts1) and all(b - a == 10 for a, b in zip(ts1, ts1[1:])),
          'DAQ list 1 (event 10 ms): every 10th cycle, the cycles of the 10 ms frames', '%d packets' % len(ts1))
    # bus time (kernel time stamps of candump)
    bus = []
    for line in open(a.out + '/bus.log'):
        m = re.match(r'\((\d+\.\d+)\) \S+ 7F1#([0-9A-F]+)', line)
        if m:
            bus.append((float(m.group(1)), bytes.fromhex(m.group(2))))
    # the events follow the ECU's cycles: on the bus, the 1 ms event's mean period is the
    # ECU's mean cycle period (stats.json: elapsed / cycles; an emulated guest skips
    # deadlines, counted as overruns), never shorter than 1 ms, and the 10 ms event's is 10 x it
    st = json.load(open(a.out + '/stats.json'))
    ecu_period = st['elapsed_ms'] / 1000.0 / st['cycles']
    means = {}
    for pid, name in ((d['first_pid'][0], '1 ms'), (l1first, '10 ms')):
        t = [tt for tt, b in bus if b and b[0] == pid]
        means[name] = (t[-1] - t[0]) / (len(t) - 1) if len(t) > 2 else 0.0
    check(0.95e-3 <= means['1 ms'] and abs(means['1 ms'] - ecu_period) <= 0.15 * ecu_period,
          'DAQ 1 ms event on the bus: mean period %.3f ms = the ECU\'s mean cycle %.3f ms (%d overruns in %d cycles)'
          % (means['1 ms'] * 1e3, ecu_period * 1e3, st['overruns'], st['cycles']))
    ratio = means['10 ms'] / means['1 ms'] if means['1 ms'] else 0.0
    check(abs(ratio - 10.0) <= 0.5, 'DAQ 10 ms event on the bus: mean period %.3f ms = %.2f x the 1 ms event\'s'
          % (means['10 ms'] * 1e3, ratio))
    # 10 ms samples vs the frames of the same cycle
    n1 = len(d['list1'])
    samples = {}
    cur = None
    for _, b in dt:
        if b[0] == l1first:
            cur = struct.unpack_from('<I', b, 1)[0]
            samples[cur] = {'health.state': b[5]}
        elif cur is not None and l1first < b[0] < l1first + n1:
            nm = d['list1'][b[0] - l1first]
            samples[cur][nm] = struct.unpack('<i', b[1:5])[0]
    by_cycle = {}
    for f in tx:
        by_cycle.setdefault(f['cycle'], {})[f['name']] = f['signals']
    nsame, diff = 0, []
    for k, s in samples.items():
        fr = by_cycle.get(k, {})
        for W in WHEELS:
            if 'TFM_Forces' + W not in fr:
                continue
            for field, msg, sig, frac, half in OUT_MAP[:4]:
                key = 'out.%s.%s' % (W, field)
                if key in s:
                    nsame += 1
                    if not close(q(s[key], frac), fr['TFM_Forces' + W][sig], half, sig):
                        diff.append('cycle %d %s' % (k, key))
    check(nsame > 1000 and not diff, 'DAQ 10 ms samples equal the output frames of the same cycle (%d values)' % nsame,
          ', '.join(diff[:4]))
    # ---- calibration
    cal = R['calibrate']
    check(cal['readback_ok'], 'the changed cells of %s (%d of %d values, mu breakpoints %d, %d) written to the '
          'working page and read back' % (cal['table'], sum(n for _, n in cal['changed']), cal['count'],
                                          cal['mu_index'], cal['mu_index'] + 1))
    check(cal['ecu_page'] == 1 and cal['switch_s'] < 1.0, 'SET_CAL_PAGE ECU -> working answered after %.3f s' % cal['switch_s'])
    check(cal['write_while_active'] == 0x33, 'no DOWNLOAD while the ECU runs on the working page (0x33)',
          str(cal['write_while_active']))
    blob = blob_bytes(a.blob_c)
    ref_path = a.out + '/reference.blob'
    mod_path = a.out + '/working.blob'
    open(ref_path, 'wb').write(blob)
    off, count = table_info(blob, 7)  # TFM_TABLE_CX_NORM (core/tfm_tables.h)
    for first, n in cal['changed']:  # the master's change: x 0.8, toward zero
        vals = struct.unpack_from('<%dh' % n, blob, off + 2 * first)
        struct.pack_into('<%dh' % n, blob, off + 2 * first, *[int(v * 4 / 5) for v in vals])
    struct.pack_into('<I', blob, len(blob) - 4, zlib.crc32(bytes(blob[:-4])) & 0xFFFFFFFF)
    open(mod_path, 'wb').write(blob)
    wv, rv = cal['working_values'], cal['reference_values']
    crc = struct.unpack_from('<I', blob, len(blob) - 4)[0]
    check(wv['health.table_crc'] == crc and rv['health.table_crc'] == struct.unpack_from('<I', open(ref_path, 'rb').read(), len(blob) - 4)[0],
          'the ECU runs the downloaded blob (TableCrc 0x%08X) and then the reference again' % crc)
    ev_mod, ev_ref = eval_outputs(a.eval, mod_path, wv), eval_outputs(a.eval, ref_path, rv)
    worst, change = 0.0, 0.0
    detail = []
    for w, W in enumerate(WHEELS):
        for f, col in (('fx_q12', 'fx_n'), ('fy_q12', 'fy_n')):
            for vals_, ev, page in ((wv, ev_mod, 'working'), (rv, ev_ref, 'reference')):
                got_ = q(vals_['out.%s.%s' % (W, f)], 12)
                err = abs(got_ - ev[w][col])
                tol = 0.02 * abs(ev[w][col]) + 20.0
                worst = max(worst, err / tol)
                if err > tol:
                    detail.append('%s %s.%s %.1f vs tirefm_eval %.1f' % (page, W, f, got_, ev[w][col]))
            change = max(change, abs(ev_mod[w]['fx_n'] - ev_ref[w]['fx_n']))
    check(not detail and change > 50.0, 'outputs on both pages as tirefm_eval predicts for the two blobs '
          '(largest predicted |dFx| %.0f N; worst error %.2f of the tolerance 2 %% + 20 N; snapshots valid after '
          '%s / %s reads, wheel status %s / %s)'
          % (change, worst, wv.get('snapshot_tries'), rv.get('snapshot_tries'),
             [wv.get('out.%s.status' % W) for W in WHEELS], [rv.get('out.%s.status' % W) for W in WHEELS]),
          '; '.join(detail[:4]))
    # the frames on the bus: working values between the switches, reference before and after.
    # Only frames with Status Valid are compared: an input that timed out in a loaded guest gives
    # Degraded (e.g. the vehicle speed replaced by the reference speed) or SafeValue frames of other
    # values; they must stay few (at most 5 % of the frames of the three windows)
    k1, kp, k2 = cal['switch_clock'], cal['pre_back_clock'], cal['back_clock']
    left_out = [0, 0]

    def fx_set(lo, hi):
        fl = [f for f in tx if f['name'] == 'TFM_ForcesFL' and lo <= f['cycle'] <= hi]
        left_out[0] += sum(1 for f in fl if f['signals']['Status'] != 2)
        left_out[1] += len(fl)
        return {f['signals']['Fx'] for f in fl if f['signals']['Status'] == 2}
    fx_b, fx_w, fx_r = fx_set(k0 - 500, k0), fx_set(k1 + 1, kp), fx_set(k2 + 1, 1 << 40)
    want_w = q(wv['out.FL.fx_q12'], 12)
    check(len(fx_b) == 1 and fx_r == fx_b and len(fx_w) == 1 and fx_w != fx_b and abs(list(fx_w)[0] - want_w) <= 1.0
          and 20 * left_out[0] <= left_out[1],
          'TFM_ForcesFL on the bus: Fx %s N before, %s N on the working page, %s N back on the reference '
          '(Valid frames; %d of %d not Valid left out)' % (
              sorted(fx_b), sorted(fx_w), sorted(fx_r), left_out[0], left_out[1]))
    print('xcp: %d checks failed' % len(FAILS) if FAILS else 'xcp: all checks passed')
    return 1 if FAILS else 0


if __name__ == '__main__':
    sys.exit(main())
