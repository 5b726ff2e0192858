"""The OMCT text table says what its column headings are: frequencies in rad/s."""

from __future__ import annotations

from hexamodel import Platform, WashoutParameters
from hexamodel.cli.omct import table_lines
from hexamodel.cueing.omct import FREQUENCIES, OmctOptions, run_omct


def test_the_frequency_columns_name_their_unit():
    result = run_omct(Platform.default(), WashoutParameters(),
                      options=OmctOptions(chain="commanded"), workers=1, frequencies=(3,),
                      tests=(1,))
    heading = table_lines(result)[1]
    assert heading[:16].rstrip() == "test \\ ω [rad/s]"
    assert heading[16:].split() == [f"{FREQUENCIES[3]:.3g}"]  # 0.398 rad/s
