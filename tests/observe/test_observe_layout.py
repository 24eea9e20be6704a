"""The bundled Foxglove layout (`grl foxglove-layout`) against Foxglove's own layout
format: foxglove-sdk's `foxglove.layouts` (typed classes generated from Foxglove's
layout schema) makes exactly the same JSON for the same panels. (Not opened in the
Foxglove app here: that needs the app.)"""

from __future__ import annotations

import json

import pytest
from observe_helpers import grl

fl = pytest.importorskip("foxglove.layouts")


def sdk_layout(watch: list[str], callees: list[str] = (), arbitrations: list[str] = ()) -> dict:
    topics = {
        "/grl/world": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
        "/grl/path": fl.BaseRendererSceneUpdateTopicSettings(visible=True),
        "/grl/pose": fl.BaseRendererPoseTopicSettings(visible=True, type="arrow"),
        "/grl/sonar": fl.BaseRendererLaserScanTopicSettings(
            visible=True, point_size=6.0, color_mode="flat", flat_color="#ff8c00"
        ),
    }
    scene = fl.ThreeDeePanel(
        title="the robot in its world",
        config=fl.ThreeDeeConfig(topics=topics, follow_tf="world", fixed_frame="world"),
    )
    series = [
        fl.PlotSeries(value="/grl/outputs/base.value.rotation", label="base rotation"),
        fl.PlotSeries(value="/grl/outputs/base.value.translation", label="base translation"),
    ] + [fl.PlotSeries(value=f"/grl/signals/{n}.value", label=n) for n in watch]
    plot = fl.PlotPanel(
        title="watched signals", config=fl.PlotConfig(paths=series, show_legend=True)
    )
    plans = fl.TablePanel(title="plans", config=fl.TableConfig(topic_path="/grl/plans.plans"))
    states = fl.StateTransitionsPanel(
        title="plans over time",
        config=fl.StateTransitionsConfig(
            paths=[
                fl.StateTransitionsSeries(value=f"/grl/plans/{n}.state", label=n) for n in callees
            ],
            show_legend=True,
        ),
    )
    winners = fl.StateTransitionsPanel(
        title="arbitrations",
        config=fl.StateTransitionsConfig(
            paths=[
                fl.StateTransitionsSeries(value=f"/grl/arbitration/{n}.winner", label=n)
                for n in arbitrations
            ],
            show_legend=True,
        ),
    )
    log = fl.LogPanel(title="log", config=fl.LogConfig(topic_to_render="/grl/log"))
    right = fl.SplitContainer(
        direction="column",
        items=[
            fl.SplitItem(proportion=2, content=plot),
            fl.SplitItem(proportion=1, content=plans),
            fl.SplitItem(proportion=1, content=states),
            fl.SplitItem(proportion=1, content=winners),
            fl.SplitItem(proportion=1, content=log),
        ],
    )
    layout = fl.Layout(
        content=fl.SplitContainer(
            direction="row",
            items=[
                fl.SplitItem(proportion=3, content=scene),
                fl.SplitItem(proportion=2, content=right),
            ],
        )
    )
    return json.loads(layout.to_json())


def test_the_bundled_layout_is_what_foxglove_sdk_makes_for_its_panels():
    r = grl("foxglove-layout", "--watch", "front,visited")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == sdk_layout(["front", "visited"])
    r = grl("foxglove-layout")
    assert json.loads(r.stdout) == sdk_layout([])


def test_a_programs_plans_and_arbitrations_get_state_transitions_series():
    r = grl("foxglove-layout", "--program", "examples/patrol.grl")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == sdk_layout([], ["go-to", "patrol"], ["base"])
