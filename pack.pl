name(proloop).
version('0.1.0').
title('Concurrent, object-oriented robot programming with a native RV-M1 core').
keywords([robotics, objects, concurrency, kinematics, scheduling, simulation]).
author('PROLoop developers', 'proloop@users.noreply.github.com').
home('https://github.com/proloop/proloop').
download('https://github.com/proloop/proloop/archive/v*.zip').
requires(prolog >= '9.0.4').
