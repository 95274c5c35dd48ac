#!/usr/bin/env python3
"""rostest node for the services of the graph (DESIGN §4), in two modes (~mode):

invalid: every invalid request (unknown law, gain type the law is not configured with, bad
  parameter-file names, a file that is not there, an unknown plant parameter, a bag name with a
  path, starting a second bag) is refused with success = false and a message, and changes
  nothing: the run in which they were made gives exactly the trace of `fel_sim run` of the
  same YAML.
switch: the compensator switches through every configured law by service mid-run (with reset,
  freeze / resume and reset requests in between); each request takes effect at the step it
  announces (effective_step): every FeedforwardCommand from that step on carries the new law,
  the one before it the old, and the whole run equals `fel_sim run` of the same YAML with the
  same changes given as scheduled events at those steps. compensator/list_laws lists exactly
  the laws of the YAML (plus fb_only) with the gains configured there, and follows each switch
  and the freeze.
"""
import json
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fel_rostest as ft  # noqa: E402
import rospy  # noqa: E402
from feedback_error_learning.msg import FeedforwardCommand  # noqa: E402
from feedback_error_learning.srv import (ListLaws, LoadParameters, SaveParameters,  # noqa: E402
                                         SetLearningLaw, SetParameter, StartRecording)
from std_srvs.srv import SetBool, Trigger  # noqa: E402

TIMEOUT = 300.0


def proxy(name, typ):
    rospy.wait_for_service(name, timeout=TIMEOUT)
    return rospy.ServiceProxy(name, typ)


class Services(unittest.TestCase):
    """Shared set-up; the two test classes below are chosen by ~mode."""

    @classmethod
    def setUpClass(cls):
        cls.ns = "/" + rospy.get_param("~ns").strip("/")
        cls.exp = rospy.get_param("~experiment")
        cls.ff = ft.Latest(cls.ns + "/compensator/feedforward", FeedforwardCommand, keep_all=True)
        c = cls.ns + "/compensator/"
        cls.set_law = proxy(c + "set_learning_law", SetLearningLaw)
        cls.set_enabled = proxy(c + "set_learning_enabled", SetBool)
        cls.reset = proxy(c + "reset", Trigger)
        cls.save = proxy(c + "save_parameters", SaveParameters)
        cls.load = proxy(c + "load_parameters", LoadParameters)
        cls.set_param = proxy(cls.ns + "/plant/set_parameter", SetParameter)
        cls.rec_start = proxy(cls.ns + "/recorder/start", StartRecording)
        cls.list_laws = proxy(c + "list_laws", ListLaws)

    def ff_law_at(self, k):
        m = self.ff.wait(lambda ms: ms[-1].step >= k, TIMEOUT, "feedforward of step %d" % k)
        with self.ff.cv:
            hit = [x for x in self.ff.msgs if x.step == k]
        self.assertTrue(hit, "feedforward of step %d not received (have up to %d)" % (k, m.step))
        return hit[0].law

    def compare_offline(self, events):
        done = ft.wait_done(self.ns, TIMEOUT * 2)
        sets = ["simulation.events=[%s]" % ", ".join(events)] if events else []
        off = ft.run_offline(self.exp, None, sets)
        na, nb, d_sel, d_all = ft.compare_traces(done["trace"], os.path.join(off, "trace.csv"))
        print("%s: graph %d rows, fel_sim %d rows (events %s): max |diff| y/u_fb/u_ff %.3g, all %.3g"
              % (self.ns, na, nb, events, d_sel, d_all), flush=True)
        self.assertEqual(na, nb)
        self.assertLessEqual(d_sel, 1e-9)



    def check_list_laws(self, active, enabled):
        """list_laws: the YAML's laws with their configured gains; `active` active."""
        cfg = rospy.get_param(self.ns + "/compensator/laws")
        r = self.list_laws()
        print("list_laws (step %d):\n%s" % (r.step, r.message), flush=True)
        self.assertEqual(sorted(d.id for d in r.laws), sorted(set(cfg) | {"fb_only"}))
        self.assertEqual(r.active_law, active)
        self.assertEqual([d.id for d in r.laws if d.active], [active])
        self.assertEqual(r.learning_enabled, enabled)
        for d in r.laws:
            self.assertEqual(len(d.gain_keys), len(d.gain_values))
            self.assertEqual(len(d.gain_keys), len(d.gain_ranges))
            self.assertEqual(len(d.gain_keys), len(d.gain_descriptions))
            gains = dict(zip(d.gain_keys, d.gain_values))
            ranges = dict(zip(d.gain_keys, d.gain_ranges))
            # the ranges of live tuning (the laws' own validation): a learning rate > 0, a momentum in [0, 1)
            if d.gain_type == "fixed":
                self.assertEqual(ranges["alpha"], "(0, inf)", d)
            if d.id in ("nn_online", "nn_integrated"):
                self.assertEqual(ranges["alpha"], "[0, 1)", d)
            law_cfg = cfg.get(d.id, {})
            linear = d.id in ("fel_gradient", "fel_muramatsu", "pit_fel", "pit_fel_improved", "vfel")
            self.assertEqual(d.gain_type, law_cfg.get("gain", "fixed") if linear else "")
            for key, value in law_cfg.items():  # every configured gain is reported with its value
                if key in ("alpha", "sigma", "lambda", "eta", "epsilon", "n_epsilon") and not d.id == "nn_offline":
                    self.assertIn(key, gains, d)
                    self.assertEqual(gains[key], float(value), (d.id, key))
            self.assertIn(d.id, r.message)
        return r


class InvalidRequests(Services):
    def test_invalid_requests_are_refused_and_change_nothing(self):
        self.ff.wait(lambda ms: ms[-1].step >= 100, TIMEOUT, "the run to start")
        before = self.ff.last().law
        checks = [
            (self.set_law("no_such_law", "", False), "unknown law"),
            (self.set_law(before, "no_such_gain", False), "gain type"),
            (self.save("../escape.json"), "plain file name"),
            (self.save("sub/dir.json"), "plain file name"),
            (self.save(""), "empty"),
            (self.load("../../etc/passwd"), "plain file name"),
            (self.load("does_not_exist.json"), "cannot open"),
            (self.set_param("no_such_parameter", 1.0), "no_such_parameter"),
            (self.rec_start("../x.bag", []), "plain file name"),
        ]
        for res, text in checks:
            self.assertFalse(res.success, res)
            self.assertIn(text, res.message)
            print("refused: %s" % res.message, flush=True)
        # Saving fb_only has nothing to save: refused as well, nothing written.
        if before == "fb_only":
            r = self.save("fb_only.json")
            self.assertFalse(r.success)
        # Parameter files that do not fit: another format, and a block of the wrong size.
        pdir = ft.scratch_dir("parameters")
        os.makedirs(pdir, exist_ok=True)
        with open(os.path.join(pdir, "not_ours.json"), "w") as f:
            json.dump({"format": "something/else", "version": 1}, f)
        with open(os.path.join(pdir, "wrong_size.json"), "w") as f:
            json.dump({"format": "feedback_error_learning/parameters", "version": 1, "law": before,
                       "blocks": {"theta": {"rows": 1, "cols": 1, "data": [1.0]}}}, f)
        for name, text in (("not_ours.json", "format"), ("wrong_size.json", "")):
            r = self.load(name)
            print("refused: %s" % r.message, flush=True)
            self.assertFalse(r.success, r)
            self.assertIn(text, r.message)
        k = self.ff.last().step
        self.assertEqual(self.ff_law_at(k + 50), before)
        self.compare_offline([])



class Switching(Services):
    def test_switch_takes_effect_at_the_announced_step(self):
        laws = rospy.get_param("~sequence", [])
        if not laws:
            cfg = rospy.get_param(self.ns + "/compensator/laws", {})
            laws = sorted(cfg.keys()) + ["fb_only"]
        self.ff.wait(lambda ms: ms[-1].step >= 200, TIMEOUT, "the run to start")
        first = prev = self.ff.last().law
        self.check_list_laws(first, True)
        events = []
        # The first law's learned parameters to a versioned file (a snapshot between two steps).
        saved = self.save(first + "_snapshot.json")
        if saved.success:
            with open(saved.path) as f:
                j = json.load(f)
            # version 2 (issue #11): the content carries an FNV-1a checksum
            self.assertEqual((j["format"], j["version"], j["law"]), ("feedback_error_learning/parameters", 3, first))
            self.assertTrue(j["checksum"].startswith("fnv1a64:"), j)
            print("saved: %s (%s)" % (saved.path, saved.message), flush=True)
        # freeze / resume learning and reset the active law, each at its announced step
        for req, ev in ((lambda: self.set_enabled(False), "learning_enabled: false"),
                        (lambda: self.set_enabled(True), "learning_enabled: true"),
                        (lambda: self.reset(), "reset_law: %s" % first)):
            r = req()
            self.assertTrue(r.success, r.message)
            s = int(r.message.rsplit(" ", 1)[1])
            events.append("{t: %.17g, %s}" % (s * 1e-3, ev))
            self.ff.wait(lambda ms: ms[-1].step >= s + 200, TIMEOUT, "200 steps after %s" % ev)
            if ev.startswith("learning_enabled"):
                self.check_list_laws(first, ev.endswith("true"))
        # switch through the laws; "law:reset" starts it afresh, a law met again resumes its state
        for entry in laws:
            law, _, reset = entry.partition(":")
            r = self.set_law(law, "", reset == "reset")
            self.assertTrue(r.success, r.message)
            s = r.effective_step
            print("switch to %s: %s (effective step %d)" % (law, r.message, s), flush=True)
            self.assertEqual(self.ff_law_at(s), law)
            if s > 0:
                self.assertEqual(self.ff_law_at(s - 1), prev)
            self.check_list_laws(law, True)
            events.append("{t: %.17g, law: %s, reset: %s}" % (s * 1e-3, law, "true" if reset == "reset" else "false"))
            prev = law
            self.ff.wait(lambda ms: ms[-1].step >= s + 300, TIMEOUT, "300 steps of %s" % law)
        # Loading the snapshot into the (now inactive) first law is accepted; it is never active
        # again, so the run still equals the offline one.
        if saved.success and prev != first:
            r = self.load(first + "_snapshot.json")
            self.assertTrue(r.success, r.message)
            print("loaded: %s" % r.message, flush=True)
        self.compare_offline(events)


if __name__ == "__main__":
    import rostest
    rospy.init_node("test_services", anonymous=True)
    mode = rospy.get_param("~mode")
    rostest.rosrun(ft.PKG, "test_services_" + mode, InvalidRequests if mode == "invalid" else Switching)
