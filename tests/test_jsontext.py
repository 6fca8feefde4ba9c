"""JSON text: the document json.dumps writes, with its rows (flat lists, flat objects in a
list) on one line each."""

import json

from hypothesis import given
from hypothesis import strategies as st

from sos_mj import jsontext

SCALARS = (
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=8)
)
DOCS = st.recursive(
    SCALARS,
    lambda children: (
        st.lists(children, max_size=5)
        | st.dictionaries(st.text(max_size=6) | st.integers(), children, max_size=5)
    ),
    max_leaves=40,
)


@given(DOCS)
def test_the_text_reads_back_as_the_document_json_dumps_writes(doc):
    assert json.loads(jsontext.dumps(doc)) == json.loads(json.dumps(doc))


def test_a_trajectory_row_and_an_event_are_one_line_each_and_other_objects_stay_indented():
    doc = {
        "mission": {"reached": True},
        "events": [{"t": 0.0, "kind": "start"}, {"t": 1.5, "kind": "seen", "at": [1, 2]}],
        "ugv_trajectory": [[0.0, -6.5, 0.0, 0.0], [0.1, -6.45, 0.0, 0.01]],
    }
    assert jsontext.dumps(doc).splitlines() == [
        "{",
        '  "mission": {',
        '    "reached": true',
        "  },",
        '  "events": [',
        '    {"t": 0.0, "kind": "start"},',
        "    {",
        '      "t": 1.5,',
        '      "kind": "seen",',
        '      "at": [1, 2]',
        "    }",
        "  ],",
        '  "ugv_trajectory": [',
        "    [0.0, -6.5, 0.0, 0.0],",
        "    [0.1, -6.45, 0.0, 0.01]",
        "  ]",
        "}",
    ]
