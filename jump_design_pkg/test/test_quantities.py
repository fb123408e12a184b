"""The quantity tables cover the messages and the model exactly: a field added to Design.msg
or DesignConstants.msg, or to model.Design, without a row fails here."""

import dataclasses

from jump_msgs_defs.msg import Design as DesignMsg
from jump_msgs_defs.msg import DesignConstants

from jump_design_pkg import convert, model, quantities
def _float_fields(message_class) -> set[str]:
    return {name for name, kind in message_class.get_fields_and_field_types().items()
            if kind == "double"}


def test_every_float_field_of_the_design_message_has_exactly_one_row():
    fields = [q.field for q in quantities.DESIGN]
    assert len(fields) == len(set(fields))
    assert set(fields) == _float_fields(DesignMsg)


def test_every_quantity_of_the_model_design_has_exactly_one_row():
    keys = [q.key for q in quantities.DESIGN]
    assert len(keys) == len(set(keys))
    assert set(keys) == set(model.DESIGN_QUANTITIES)


def test_every_design_constant_has_a_row_in_message_and_model():
    fields = {q.field for q in quantities.CONSTANTS}
    assert fields == _float_fields(DesignConstants)
    assert fields == {f.name for f in dataclasses.fields(model.Constants)}


def test_the_pure_design_report_equals_the_message_round_trip():
    design, objective = model.solve_design(0.1, jump_rate=0.92)
    report = model.design_report(design, objective, "abc")
    msg = convert.fill_design_msg(DesignMsg(), design, objective, "abc")
    assert report == convert.design_msg_to_dict(msg)
    assert report["mass_rate_optimal"] is True and report["E"] == model.Constants().e


def test_every_key_has_a_unit():
    for q in quantities.DESIGN + quantities.CONSTANTS:
        assert q.unit and q.label, q
