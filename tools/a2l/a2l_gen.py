#!/usr/bin/python3
"""Generate the A2L (ASAM MCD-2 MC 1.6) of the tirefm ECU from its sources of truth.

    tools/a2l/a2l_gen.py --target linux|m4 --elf ELF --dbc can/tirefm.dbc --out FILE.a2l

Host tool, run by the build (make a2l; Debian's python3-pyelftools). Nothing in
the A2L is written by hand; every fact comes from:
  the linked program (ELF)    addresses: the symbols of the calibration blob and of
                              the application object (m4: the image's own addresses;
                              linux: the documented bases tfm_xcp_ecu_*_base of
                              tirefm_ecu, read from the ELF), the layout of tfm_app_t
                              (DWARF: member offsets, types, array lengths), and the
                              calibration blob itself (the bytes of the symbol
                              tfm_default_calibration: axes, tables, Q formats, units);
  core/tfm_estimator.h,       the descriptions and units of the inputs, outputs and
  firmware/tfm_app.h,         health fields (their doc comments), the Q format from
  can/tfm_can_rx.h            the name suffix (_q16 Q16.16, _q12 Q20.12, _q28 Q4.28);
  core/tfm_tables.h           the table names and descriptions;
  can/tirefm.dbc              the XCP CAN ids (messages with TfmXcp 1 / 2);
  firmware/tfm_xcp.h          the DAQ limits and events, MAX_CTO / MAX_DTO.
The syntax is checked by tools/a2l/a2l_check.py (an independent grammar).
"""
import argparse
import re
import struct
import sys
from pathlib import Path

from elftools.elf.elffile import ELFFile

ROOT = Path(__file__).resolve().parents[2]
WHEELS = ['FL', 'FR', 'RL', 'RR']
QUNITS = ['N m', 'N/rad', 'N per unit slip', 'rad/s', 'm/s', 'kPa', 'rad', 's/m', 'N', 'm', 'us']


def die(msg):
    sys.exit('a2l_gen: ' + msg)


# ---- sources: headers -------------------------------------------------------------------
def field_comments(*headers):
    """{member name: doc comment} of every `type name; /**< text */` in the headers."""
    out = {}
    for h in headers:
        for m in re.finditer(r'\b(\w+)(?:\[[^\]]*\])?;\s*/\*\*<\s*(.*?)\s*\*/', (ROOT / h).read_text()):
            out.setdefault(m.group(1), re.sub(r'\s+', ' ', m.group(2)))
    return out


def table_names():
    text = (ROOT / 'core/tfm_tables.h').read_text()
    out = {}
    for m in re.finditer(r'TFM_TABLE_(\w+)\s*=\s*(\d+),?\s*/\*\*<\s*(.*?)\*/', text, re.S):
        out[int(m.group(2))] = (m.group(1), re.sub(r'\s+', ' ', m.group(3)).strip())
    return out


def xcp_limits():
    text = (ROOT / 'firmware/tfm_xcp.h').read_text()
    val = lambda n: int(re.search(r'#define %s (\d+)u' % n, text).group(1))
    return {k: val(k) for k in ('TFM_XCP_MAX_CTO', 'TFM_XCP_MAX_DTO', 'TFM_XCP_DAQ_LISTS', 'TFM_XCP_EVENTS',
                                'TFM_XCP_ENTRY_MAX')}


def xcp_ids(dbc):
    text = Path(dbc).read_text()
    roles = {int(v): int(i) for i, v in re.findall(r'^BA_ "TfmXcp" BO_ (\d+) (\d+);', text, re.M)}
    if sorted(roles) != [1, 2]:
        die('%s: no XCP_Cmd / XCP_Res messages (BA_ "TfmXcp" BO_ ... 1 / 2)' % dbc)
    return roles[1], roles[2]


# ---- sources: the ELF -------------------------------------------------------------------
class Elf:
    def __init__(self, path):
        self.f = open(path, 'rb')
        self.elf = ELFFile(self.f)
        self.syms = {}
        for sec in self.elf.iter_sections():
            if sec.header.sh_type in ('SHT_SYMTAB', 'SHT_DYNSYM'):
                for s in sec.iter_symbols():
                    if s.name and s['st_shndx'] != 'SHN_UNDEF':
                        self.syms.setdefault(s.name, s)
        self.dwarf = self.elf.get_dwarf_info() if self.elf.has_dwarf_info() else None
        self.pie = self.elf.header.e_type == 'ET_DYN'

    def sym(self, name):
        if name not in self.syms:
            die('symbol %s not in the ELF' % name)
        return self.syms[name]

    def read(self, addr, size):
        for seg in self.elf.iter_segments():
            if seg['p_type'] == 'PT_LOAD' and seg['p_vaddr'] <= addr and addr + size <= seg['p_vaddr'] + seg['p_filesz']:
                self.f.seek(seg['p_offset'] + addr - seg['p_vaddr'])
                return self.f.read(size)
        die('address 0x%x (%d bytes) not in a loaded segment' % (addr, size))

    def u32_value(self, name):
        s = self.sym(name)
        return struct.unpack('<I', self.read(s['st_value'], 4))[0]

    # DWARF: typedef name -> DIE, and a type's layout
    def typedef(self, name):
        for cu in self.dwarf.iter_CUs():
            for die_ in cu.iter_DIEs():
                if die_.tag == 'DW_TAG_typedef' and die_.attributes.get('DW_AT_name') and \
                        die_.attributes['DW_AT_name'].value.decode() == name:
                    return die_.get_DIE_from_attribute('DW_AT_type')
        die('type %s not in the DWARF of the ELF' % name)

    def variable_member_offset(self, var, member):
        """DWARF offset of `member` in the global variable `var`'s struct type."""
        for cu in self.dwarf.iter_CUs():
            for d in cu.iter_DIEs():
                if d.tag == 'DW_TAG_variable' and d.attributes.get('DW_AT_name') and \
                        d.attributes['DW_AT_name'].value.decode() == var and 'DW_AT_type' in d.attributes:
                    t = strip(d.get_DIE_from_attribute('DW_AT_type'))
                    for m in t.iter_children():
                        if m.attributes.get('DW_AT_name') and m.attributes['DW_AT_name'].value.decode() == member:
                            return m.attributes['DW_AT_data_member_location'].value
        die('%s.%s not in the DWARF' % (var, member))


def strip(t):
    while t.tag in ('DW_TAG_typedef', 'DW_TAG_const_type', 'DW_TAG_volatile_type'):
        t = t.get_DIE_from_attribute('DW_AT_type')
    return t


def leaves(t, path, off, out):
    """(path, offset, datatype) of every scalar inside type t."""
    t = strip(t)
    if t.tag == 'DW_TAG_structure_type':
        for m in t.iter_children():
            if m.tag == 'DW_TAG_member' and 'DW_AT_name' in m.attributes:
                leaves(m.get_DIE_from_attribute('DW_AT_type'), path + [m.attributes['DW_AT_name'].value.decode()],
                       off + m.attributes['DW_AT_data_member_location'].value, out)
    elif t.tag == 'DW_TAG_array_type':
        el = t.get_DIE_from_attribute('DW_AT_type')
        sub = [c for c in t.iter_children() if c.tag == 'DW_TAG_subrange_type'][0]
        n = sub.attributes['DW_AT_upper_bound'].value + 1 if 'DW_AT_upper_bound' in sub.attributes else \
            sub.attributes['DW_AT_count'].value
        esize = type_size(el)
        for i in range(n):
            leaves(el, path + [str(i)], off + i * esize, out)
    elif t.tag == 'DW_TAG_base_type':
        size = t.attributes['DW_AT_byte_size'].value
        signed = t.attributes['DW_AT_encoding'].value in (5, 6)  # DW_ATE_signed, signed_char
        out.append((path, off, {(1, 1): 'SBYTE', (1, 0): 'UBYTE', (2, 1): 'SWORD', (2, 0): 'UWORD',
                                (4, 1): 'SLONG', (4, 0): 'ULONG', (8, 1): 'A_INT64', (8, 0): 'A_UINT64'}[(size, int(signed))]))
    elif t.tag == 'DW_TAG_enumeration_type':
        out.append((path, off, 'ULONG' if t.attributes['DW_AT_byte_size'].value == 4 else 'UBYTE'))


def type_size(t):
    t = strip(t)
    if 'DW_AT_byte_size' in t.attributes:
        return t.attributes['DW_AT_byte_size'].value
    if t.tag == 'DW_TAG_array_type':
        sub = [c for c in t.iter_children() if c.tag == 'DW_TAG_subrange_type'][0]
        return (sub.attributes['DW_AT_upper_bound'].value + 1) * type_size(t.get_DIE_from_attribute('DW_AT_type'))
    die('size of %s unknown' % t.tag)


# ---- what is measured ------------------------------------------------------------------------
def measured(path):
    """A2L name of a tfm_app_t leaf worth seeing, or None."""
    p = path
    if p[0] == 'in' and p[1] == 'wheel':
        return 'in.%s.%s' % (WHEELS[int(p[2])], p[3])
    if p[0] == 'in' and len(p) == 3:
        return 'in.%s.%s' % (('front', 'rear')[int(p[2])], p[1])  # the per-axle inputs
    if p[0] == 'in':
        return 'in.' + p[1]
    if p[0] == 'out' and p[1] == 'wheel':
        return 'out.%s.%s' % (WHEELS[int(p[2])], p[3])
    if p[0] == 'est' and p[1] in ('active', 'pending'):
        return 'est.' + p[1]
    if p[0] == 'est' and p[1] == 'state':
        return 'est.%s.%s' % (WHEELS[int(p[2])], p[3])
    if p[0] == 'rx' and p[1] == 'total':
        return 'rx.' + p[2]
    if len(p) == 1 and p[0] in ('cycle', 'seen_inputs', 'overruns', 'max_step_us', 'table_crc', 'table_id',
                                'state', 'mu_fallback', 'mu_degraded', 'slot100'):
        return 'health.' + p[0]
    return None


def qformat(name):
    m = re.search(r'_q(\d+)$', name)
    return int(m.group(1)) if m else None


def unit_of(comment):
    for tok in [t.strip() for t in comment.split(',')]:
        for u in QUNITS:
            if tok == u or tok.startswith(u + ' ('):
                return u
    return ''


def a2l_str(s):
    return '"%s"' % s.replace('\\', '\\\\').replace('"', '\\"')


LIMITS = {'SBYTE': (-128, 127), 'UBYTE': (0, 255), 'SWORD': (-32768, 32767), 'UWORD': (0, 65535),
          'SLONG': (-2147483648, 2147483647), 'ULONG': (0, 4294967295)}
UNIT_NAMES = {1: '', 2: 'N', 3: 'm', 4: 'rad', 5: 'kPa', 6: '1/rad', 7: 's/m', 8: 'm/s'}
QTY_NAMES = {1: 'LOAD', 2: 'MU', 3: 'PRESSURE', 4: 'SLIP_RATIO', 5: 'SLIP_ANGLE', 6: 'CAMBER', 7: 'SPEED'}


class Compu:
    def __init__(self):
        self.methods = {}

    def get(self, frac, unit):
        if frac is None or frac == 0:
            key = 'CM_IDENTICAL' + (('_' + re.sub(r'\W', '_', unit)) if unit else '')
            self.methods.setdefault(key, ('IDENTICAL', unit, None))
            return key
        key = 'CM_Q%d%s' % (frac, ('_' + re.sub(r'\W', '_', unit)) if unit else '')
        self.methods.setdefault(key, ('LINEAR', unit, frac))
        return key

    def emit(self, o):
        for name, (kind, unit, frac) in sorted(self.methods.items()):
            desc = 'identity' if kind == 'IDENTICAL' else '%d fraction bits: phys = raw / 2^%d' % (frac, frac)
            o.append('    /begin COMPU_METHOD %s %s\n      %s "%%12.6" %s\n' % (name, a2l_str(desc), kind, a2l_str(unit)))
            if kind == 'LINEAR':
                o.append('      COEFFS_LINEAR %r 0\n' % (1.0 / (1 << frac)))
            o.append('    /end COMPU_METHOD\n')


def parse_blob(b):
    if b[:4] != b'TFMB':
        die('the calibration symbol does not hold a TFMB blob')
    total, nax, ntab, axdir, tabdir = struct.unpack_from('<IHHII', b, 8)
    tire = b[24:48].split(b'\0')[0].decode()
    axes = []
    for i in range(nax):
        qty, length, frac, unit, flags, _r, off = struct.unpack_from('<HHBBBBI', b, axdir + 16 * i)
        axes.append(dict(qty=qty, length=length, frac=frac, unit=unit, off=off,
                         pts=struct.unpack_from('<%di' % length, b, off)))
    tables = []
    for i in range(ntab):
        tid, dims, frac, unit, vt, a0, a1, a2, _r, _r2, off, count = struct.unpack_from('<HBBBBBBBBHII', b, tabdir + 20 * i)
        tables.append(dict(id=tid, dims=dims, frac=frac, unit=unit, axes=[a0, a1, a2][:dims], off=off, count=count))
    return dict(total=total, tire=tire, axes=axes, tables=tables, bytes=b)


def generate(a):
    elf = Elf(a.elf)
    cmd_id, res_id = xcp_ids(a.dbc)
    lim = xcp_limits()
    cal_sym = elf.sym('tfm_default_calibration')
    blob = parse_blob(elf.read(cal_sym['st_value'], cal_sym['st_size']))
    if a.target == 'm4':
        cal_addr = cal_sym['st_value']
        app_addr = elf.sym('tfm_xcp_vec')['st_value'] + elf.variable_member_offset('tfm_xcp_vec', 'app')
        where = 'the Cortex-M4 image %s: addresses of its ELF symbols' % Path(a.elf).name
    else:
        cal_addr = elf.u32_value('tfm_xcp_ecu_cal_base')
        app_addr = elf.u32_value('tfm_xcp_ecu_app_base')
        where = 'tirefm_ecu (Linux): the XCP address bases tfm_xcp_ecu_cal_base / _app_base of its ELF'
    app_t = elf.typedef('tfm_app_t')
    app_size = type_size(app_t)
    fields = []
    leaves(app_t, [], 0, fields)
    comments = field_comments('core/tfm_estimator.h', 'firmware/tfm_app.h', 'can/tfm_can_rx.h')
    tnames = table_names()
    compu = Compu()
    o = []
    body = []
    # ---- measurements
    nmeas = 0
    for path, off, dt in fields:
        name = measured(path)
        if name is None or dt not in LIMITS:
            continue
        leaf = [p for p in path if not p.isdigit()][-1]  # an array element: its array's name
        c = comments.get(leaf, leaf)
        unit = unit_of(c)
        frac = qformat(leaf)
        cm = compu.get(frac, unit)
        lo, hi = LIMITS[dt]
        scale = 1.0 / (1 << frac) if frac else 1.0
        body.append('    /begin MEASUREMENT %s %s\n      %s %s 0 0 %r %r\n      ECU_ADDRESS 0x%08X\n'
                    '    /end MEASUREMENT\n' % (name, a2l_str('%s (tfm_app_t.%s)' % (c, '.'.join(path))), dt, cm,
                                                 lo * scale, hi * scale, app_addr + off))
        nmeas += 1
    # ---- characteristics: axes, tables, header values
    axis_names = []
    for i, ax in enumerate(blob['axes']):
        nm = 'AX_%s' % QTY_NAMES.get(ax['qty'], 'Q%d' % ax['qty'])
        if nm in axis_names:
            nm = '%s_%d' % (nm, i)
        axis_names.append(nm)
        unit = UNIT_NAMES.get(ax['unit'], '')
        cm = compu.get(ax['frac'], unit)
        s = 1.0 / (1 << ax['frac'])
        body.append('    /begin AXIS_PTS %s %s\n      0x%08X NO_INPUT_QUANTITY RL_AXIS_S32 0 %s %d %r %r\n'
                    '      DEPOSIT ABSOLUTE\n    /end AXIS_PTS\n' % (
                        nm, a2l_str('axis %d of the blob: %s, %d breakpoints (int32 Q%d)' % (
                            i, QTY_NAMES.get(ax['qty'], '?').lower(), ax['length'], ax['frac'])),
                        cal_addr + ax['off'], cm, ax['length'], -2147483648 * s, 2147483647 * s))
    kinds = {1: 'CURVE', 2: 'MAP', 3: 'CUBOID'}
    for t in blob['tables']:
        tname, tdesc = tnames.get(t['id'], ('TABLE_%d' % t['id'], ''))
        unit = UNIT_NAMES.get(t['unit'], '')
        cm = compu.get(t['frac'], unit)
        s = 1.0 / (1 << t['frac'])
        body.append('    /begin CHARACTERISTIC %s %s\n      %s 0x%08X RL_S16 0 %s %r %r\n' % (
            tname, a2l_str(tdesc + ' (first axis slowest)'), kinds[t['dims']], cal_addr + t['off'], cm,
            -32768 * s, 32767 * s))
        for k, ai in enumerate(t['axes']):
            ax = blob['axes'][ai]
            acm = compu.get(ax['frac'], UNIT_NAMES.get(ax['unit'], ''))
            sa = 1.0 / (1 << ax['frac'])
            body.append('      /begin AXIS_DESCR COM_AXIS NO_INPUT_QUANTITY %s %d %r %r\n        AXIS_PTS_REF %s\n'
                        '      /end AXIS_DESCR\n' % (acm, ax['length'], min(ax['pts']) * sa, max(ax['pts']) * sa,
                                                    axis_names[ai]))
        body.append('    /end CHARACTERISTIC\n')
    body.append('    /begin CHARACTERISTIC BLOB.format_version "calibration blob format version (header, read only)"\n'
                '      VALUE 0x%08X RL_U16 0 CM_IDENTICAL 0 65535\n      READ_ONLY\n    /end CHARACTERISTIC\n' % (cal_addr + 4))
    compu.get(None, '')
    body.append('    /begin CHARACTERISTIC BLOB.tire_id %s\n      VAL_BLK 0x%08X RL_U8 0 CM_IDENTICAL 0 255\n'
                '      NUMBER 24\n      READ_ONLY\n    /end CHARACTERISTIC\n' % (
                    a2l_str('tire id of the calibration, NUL-padded ASCII (header, read only); this build: %s' % blob['tire']),
                    cal_addr + 24))
    # ---- file
    o.append('ASAP2_VERSION 1 61\n')
    o.append('/* GENERATED by tools/a2l/a2l_gen.py from %s, core/ firmware/ can/ headers and can/tirefm.dbc;\n'
             '   do not edit: make a2l regenerates it. */\n' % where)
    o.append('/begin PROJECT tirefm "tirefm tire-force module"\n')
    o.append('  /begin HEADER "tirefm ECU, XCP on CAN"\n    VERSION "%s"\n    PROJECT_NO TIREFM\n  /end HEADER\n' % a.target)
    o.append('  /begin MODULE %s %s\n' % ('tirefm_' + a.target, a2l_str(where)))
    o.append('    /begin MOD_COMMON "tirefm"\n      BYTE_ORDER MSB_LAST\n      ALIGNMENT_BYTE 1\n      ALIGNMENT_WORD 2\n'
             '      ALIGNMENT_LONG 4\n    /end MOD_COMMON\n')
    o.append('    /begin MOD_PAR "tirefm"\n      NO_OF_INTERFACES 1\n')
    o.append('      /begin MEMORY_SEGMENT Calibration "calibration blob: page 0 reference, page 1 working (RAM)"\n'
             '        DATA FLASH INTERN 0x%08X 0x%X -1 -1 -1 -1 -1\n'
             '        /begin IF_DATA XCP\n          /begin SEGMENT 0 2 0 0 0\n'
             '            /begin PAGE 0 ECU_ACCESS_WITH_XCP_ONLY XCP_READ_ACCESS_WITH_ECU_ONLY XCP_WRITE_ACCESS_NOT_ALLOWED\n'
             '            /end PAGE\n'
             '            /begin PAGE 1 ECU_ACCESS_WITH_XCP_ONLY XCP_READ_ACCESS_WITH_ECU_ONLY XCP_WRITE_ACCESS_WITH_ECU_ONLY\n'
             '            /end PAGE\n          /end SEGMENT\n        /end IF_DATA\n'
             '      /end MEMORY_SEGMENT\n' % (cal_addr, blob['total']))
    o.append('      /begin MEMORY_SEGMENT Measurement "the application object tfm_app_t (read only)"\n'
             '        VARIABLES RAM INTERN 0x%08X 0x%X -1 -1 -1 -1 -1\n      /end MEMORY_SEGMENT\n' % (app_addr, app_size))
    o.append('    /end MOD_PAR\n')
    o.append('    /begin IF_DATA XCP\n'
             '      /begin PROTOCOL_LAYER 0x0100 1000 1000 0 0 0 0 0 %d %d BYTE_ORDER_MSB_LAST ADDRESS_GRANULARITY_BYTE\n'
             '        OPTIONAL_CMD GET_COMM_MODE_INFO\n        OPTIONAL_CMD GET_ID\n        OPTIONAL_CMD GET_SEED\n'
             '        OPTIONAL_CMD UNLOCK\n        OPTIONAL_CMD SET_MTA\n        OPTIONAL_CMD UPLOAD\n'
             '        OPTIONAL_CMD SHORT_UPLOAD\n        OPTIONAL_CMD DOWNLOAD\n        OPTIONAL_CMD SET_CAL_PAGE\n'
             '        OPTIONAL_CMD GET_CAL_PAGE\n        OPTIONAL_CMD GET_DAQ_CLOCK\n'
             '      /end PROTOCOL_LAYER\n' % (lim['TFM_XCP_MAX_CTO'], lim['TFM_XCP_MAX_DTO']))
    o.append('      /begin DAQ DYNAMIC %d %d 0 OPTIMISATION_TYPE_DEFAULT ADDRESS_EXTENSION_FREE\n'
             '        IDENTIFICATION_FIELD_TYPE_ABSOLUTE GRANULARITY_ODT_ENTRY_SIZE_DAQ_BYTE %d NO_OVERLOAD_INDICATION\n'
             '        /begin TIMESTAMP_SUPPORTED 1 SIZE_DWORD UNIT_1MS TIMESTAMP_FIXED\n        /end TIMESTAMP_SUPPORTED\n'
             '        /begin EVENT "1ms" "1ms" 0 DAQ 255 1 6 0\n        /end EVENT\n'
             '        /begin EVENT "10ms" "10ms" 1 DAQ 255 10 6 0\n        /end EVENT\n'
             '      /end DAQ\n' % (lim['TFM_XCP_DAQ_LISTS'], lim['TFM_XCP_EVENTS'], lim['TFM_XCP_ENTRY_MAX']))
    o.append('      /begin XCP_ON_CAN 0x0100\n        CAN_ID_MASTER 0x%03X\n        CAN_ID_SLAVE 0x%03X\n'
             '        BAUDRATE 500000\n      /end XCP_ON_CAN\n    /end IF_DATA\n' % (cmd_id, res_id))
    o.append('    /begin RECORD_LAYOUT RL_S16\n      FNC_VALUES 1 SWORD COLUMN_DIR DIRECT\n    /end RECORD_LAYOUT\n')
    o.append('    /begin RECORD_LAYOUT RL_U16\n      FNC_VALUES 1 UWORD COLUMN_DIR DIRECT\n    /end RECORD_LAYOUT\n')
    o.append('    /begin RECORD_LAYOUT RL_U8\n      FNC_VALUES 1 UBYTE COLUMN_DIR DIRECT\n    /end RECORD_LAYOUT\n')
    o.append('    /begin RECORD_LAYOUT RL_AXIS_S32\n      AXIS_PTS_X 1 SLONG INDEX_INCR DIRECT\n    /end RECORD_LAYOUT\n')
    compu.emit(o)
    o.extend(body)
    o.append('  /end MODULE\n/end PROJECT\n')
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(''.join(o))
    print('a2l_gen: %s: %d MEASUREMENTs, %d axes, %d tables, %d COMPU_METHODs (%s)' % (
        a.out, nmeas, len(blob['axes']), len(blob['tables']), len(compu.methods), a.target))


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--target', choices=('linux', 'm4'), required=True)
    p.add_argument('--elf', required=True)
    p.add_argument('--dbc', default=str(ROOT / 'can/tirefm.dbc'))
    p.add_argument('--out', required=True)
    generate(p.parse_args())


if __name__ == '__main__':
    main()
