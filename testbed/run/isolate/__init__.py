"""Isolation: which fault hypotheses explain the alarms.

isolation   single-fault hypotheses, the structural rules, validity isolation
estimation  each consistent hypothesis's fault estimated after the alarm, GLR ranking
"""
