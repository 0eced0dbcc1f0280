; no key opens the vault: no plan, full or scrubbed
(define (problem locks-3) (:domain locks)
  (:objects robot1 - robot hall vault - room hall-door vault-door - place)
  (:init (at robot1 hall-door) (inroom hall-door hall) (door hall-door hall)
         (inroom vault-door vault) (door vault-door vault)
         (connected hall vault) (connected vault hall) (locked hall vault) (locked vault hall))
  (:goal (at robot1 vault-door)))
