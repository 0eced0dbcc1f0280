; inspectors' days: a mutex group (one day is today) and binary facts set by conditional effects
; over a static relation, so tgc's SAS+ variables are Fast Downward's, to compare their order
(define (domain inspection)
  (:requirements :strips :typing :conditional-effects)
  (:types day site job)
  (:predicates (today ?d - day) (next ?d ?e - day) (due ?j - job ?d - day ?s - site) (done ?j - job) (signed ?s - site))
  (:action inspect :parameters (?d ?e - day ?s - site)
    :precondition (and (today ?d) (next ?d ?e))
    :effect (and (not (today ?d)) (today ?e) (forall (?j - job) (when (due ?j ?d ?s) (done ?j)))))
  (:action sign :parameters (?s - site ?j - job)
    :precondition (done ?j)
    :effect (signed ?s)))
