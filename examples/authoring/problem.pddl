; A problem of examples/authoring/carry.yaml: bring the box to the lab, charge the drill.
(define (problem carry-box-and-charge)
  (:domain carry)
  (:objects
    hall lab - room
    rover - robot
    box - thing
    drill - tool)
  (:init
    (at rover hall)
    (door base hall) (door hall base) (door hall lab) (door lab hall)
    (lies box base) (lies drill lab))
  (:goal (and (lies box lab) (charged drill))))
