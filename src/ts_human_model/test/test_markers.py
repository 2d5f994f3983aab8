import pytest

from ts_human_model.errors import MarkerMapError
from ts_human_model.markers import load_marker_map, parse_marker_map, strip_prefix


def test_default_map_is_plug_in_gait_upper_body(model):
    m = load_marker_map(segments=set(model.segment_joint))
    assert m.name == 'plug_in_gait_upper_body'
    for label in ('LFHD', 'RBHD', 'C7', 'CLAV', 'STRN', 'LSHO', 'RELB', 'LWRA', 'RWRB', 'RFIN'):
        assert label in m.labels
    assert load_marker_map('pyomeca_right_arm', set(model.segment_joint)).labels[0] == 'ASISr'
    rel = load_marker_map('paper_relative')
    assert {d.relative_to for d in rel.markers if d.relative_to} == {'LSHO', 'RSHO'}


def test_labels_match_with_or_without_subject_prefix():
    m = load_marker_map()
    found = m.resolve(['Derrick:LSHO', 'RSHO', 'Other:C7'])
    assert found[m.labels.index('LSHO')] == 0
    assert found[m.labels.index('RSHO')] == 1
    assert found[m.labels.index('C7')] == 2
    assert found[m.labels.index('LFHD')] is None
    assert strip_prefix('Subject:LFIN') == 'LFIN'


def test_no_matching_label_lists_the_expected_ones():
    m = load_marker_map()
    with pytest.raises(MarkerMapError, match=r'expected .*LFHD.*RFIN') as err:
        m.resolve(['hand_top', 'pillow_left'])
    assert '\n' not in str(err.value)


@pytest.mark.parametrize('text,match', [
    ('markers: {A: {segment: head}}', 'offset'),
    ('markers: {A: {segment: head, offset: [1, 2]}}', 'offset'),
    ('markers: {A: {segment: nose, offset: [0, 0, 0]}}', 'unknown segment'),
    ('markers: {A: {segment: head, offset: [0, 0, 0], relative_to: B}}', 'not in the map'),
    ('markers: {}', 'non-empty'),
    ('markers: [oops', 'YAML'),
])
def test_malformed_maps_are_rejected(model, text, match):
    with pytest.raises(MarkerMapError, match=match):
        parse_marker_map(text, set(model.segment_joint))


def test_unknown_map_name():
    with pytest.raises(MarkerMapError, match='bundled maps'):
        load_marker_map('/no/such/map.yaml')
