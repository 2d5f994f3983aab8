from glob import glob

from setuptools import find_packages, setup

package_name = 'ts_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: []},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/scenarios', glob('scenarios/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='Simulated stereo head, rendered objects, scripted teacher and bag generator.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'scene_sim = ts_sim.scene_sim_node:main',
            'make_bags = ts_sim.make_bags:main',
            'make_mocap_bag = ts_sim.mocap_teacher:main',
        ],
    },
)
